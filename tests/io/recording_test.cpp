#include "endure/io/recording.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "endure/core/errors.hpp"
#include "endure/metrics/run.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

// The paper scenario with obstacles and a short horizon, so the header has every part.
ScenarioDef scenario_with_obstacles(std::int64_t iterations) {
  ScenarioDef def = paper_scenario_def();
  def.iterations = iterations;
  def.obstacles.discs.push_back({Vec2{0.8, -0.5}, 0.1});
  def.obstacles.polygons.push_back({{Vec2{-0.3, -0.7}, Vec2{-0.1, -0.7}, Vec2{-0.2, -0.5}}});
  return def;
}

void expect_same_frame(const RecordingFrame& a, const RecordingFrame& b) {
  ASSERT_EQ(a.iteration, b.iteration);
  ASSERT_EQ(a.pose.size(), b.pose.size());
  for (std::size_t i = 0; i < a.pose.size(); ++i) {
    // Poses and energy are stored as float32.
    EXPECT_EQ(static_cast<float>(a.pose[i].x), static_cast<float>(b.pose[i].x));
    EXPECT_EQ(static_cast<float>(a.pose[i].y), static_cast<float>(b.pose[i].y));
    EXPECT_EQ(static_cast<float>(a.pose[i].theta), static_cast<float>(b.pose[i].theta));
    EXPECT_EQ(static_cast<float>(a.energy_pct[i]), static_cast<float>(b.energy_pct[i]));
  }
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.task_kind, b.task_kind);
  EXPECT_EQ(a.task_target, b.task_target);
  EXPECT_EQ(a.carrying, b.carrying);
  EXPECT_EQ(a.alive, b.alive);
  EXPECT_EQ(a.treasure_available, b.treasure_available);
  ASSERT_EQ(a.stations.size(), b.stations.size());
  for (std::size_t s = 0; s < a.stations.size(); ++s) {
    EXPECT_EQ(a.stations[s].occupant, b.stations[s].occupant);
    EXPECT_EQ(a.stations[s].occupant_charging, b.stations[s].occupant_charging);
    EXPECT_EQ(a.stations[s].queue, b.stations[s].queue);
  }
  EXPECT_EQ(a.edges, b.edges);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].kind, b.events[k].kind);
    EXPECT_EQ(a.events[k].iteration, b.events[k].iteration);
    EXPECT_EQ(a.events[k].robot, b.events[k].robot);
    EXPECT_EQ(a.events[k].treasure, b.events[k].treasure);
    EXPECT_EQ(a.events[k].bin, b.events[k].bin);
    EXPECT_EQ(static_cast<float>(a.events[k].value), static_cast<float>(b.events[k].value));
  }
  EXPECT_EQ(a.treasures_delivered, b.treasures_delivered);
  EXPECT_EQ(a.treasure_value_delivered, b.treasure_value_delivered);
  EXPECT_EQ(a.deaths, b.deaths);
}

TEST(Recording, RoundTripsEveryFrameOfARun) {
  const Scenario scenario = make_scenario(scenario_with_obstacles(1500));
  Simulation sim(scenario, "energy-aware", 7);
  RecordingWriter writer(make_recording_meta(scenario, "energy-aware", 7, 1));
  std::vector<RecordingFrame> captured;
  std::size_t edges_seen = 0;
  for (int k = 0; k < 1500; ++k) {
    sim.step();
    writer.observe(sim);
    captured.push_back(capture_frame(sim));
    edges_seen += captured.back().edges.size();
  }
  const Recording rec = parse_recording(writer.bytes());
  ASSERT_EQ(rec.frames.size(), captured.size());
  for (std::size_t k = 0; k < captured.size(); ++k) expect_same_frame(captured[k], rec.frames[k]);
  // The run must exercise the variable parts, or the round trip proves little.
  EXPECT_GT(edges_seen, 0U);
  EXPECT_EQ(rec.frames.front().iteration, 1);
  EXPECT_EQ(rec.frames.back().iteration, 1500);
}

TEST(Recording, HeaderKeepsTheScenarioGeometry) {
  const Scenario scenario = make_scenario(scenario_with_obstacles(10));
  RecordingWriter writer(make_recording_meta(scenario, "greedy", 42, 3));
  Simulation sim(scenario, "greedy", 42);
  sim.step();
  writer.observe(sim);
  const RecordingMeta m = parse_recording(writer.bytes()).meta;
  const ScenarioDef& def = scenario.def();
  EXPECT_EQ(m.policy, "greedy");
  EXPECT_EQ(m.seed, 42U);
  EXPECT_EQ(m.record_every, 3);
  EXPECT_EQ(m.scenario_hash, scenario.hash_hex());
  EXPECT_EQ(m.dt_s, def.dt_s);
  EXPECT_EQ(m.x_min_m, def.arena.x_min_m);
  EXPECT_EQ(m.y_max_m, def.arena.y_max_m);
  ASSERT_EQ(m.treasure_m.size(), def.sites.treasures.size());
  for (std::size_t j = 0; j < m.treasure_m.size(); ++j) {
    EXPECT_EQ(m.treasure_m[j].x, def.sites.treasures[j].position_m.x);
    EXPECT_EQ(m.treasure_value[j], def.sites.treasures[j].value);
  }
  EXPECT_EQ(m.bin_m.size(), def.sites.bins.size());
  ASSERT_EQ(m.station_m.size(), def.sites.stations.size());
  EXPECT_EQ(m.station_m[1].y, def.sites.stations[1].position_m.y);
  ASSERT_EQ(m.disc_obstacles.size(), 1U);
  EXPECT_EQ(m.disc_obstacles[0].second, 0.1);
  ASSERT_EQ(m.polygon_obstacles.size(), 1U);
  EXPECT_EQ(m.polygon_obstacles[0].size(), 3U);
  EXPECT_EQ(m.robot_count(), scenario.robot_count());
}

TEST(Recording, EveryKthIterationKeepsAllEvents) {
  const Scenario scenario = make_scenario(scenario_with_obstacles(3000));
  Simulation sim(scenario, "energy-aware", 1);
  RecordingWriter writer(make_recording_meta(scenario, "energy-aware", 1, 100));
  std::size_t events = 0;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    writer.observe(sim);
    const StepEvents& e = sim.events();
    events += e.deaths.size() + e.pickups.size() + e.deliveries.size() + e.charge_starts.size() +
              e.charge_ends.size();
  }
  const Recording rec = parse_recording(writer.bytes());
  ASSERT_EQ(rec.frames.size(), 31U);  // iteration 1, then 100, 200, ..., 3000
  EXPECT_EQ(rec.frames[0].iteration, 1);
  EXPECT_EQ(rec.frames[1].iteration, 100);
  EXPECT_EQ(rec.frames.back().iteration, 3000);
  std::size_t recorded = 0;
  for (const RecordingFrame& f : rec.frames) {
    for (const RecordedEvent& e : f.events) EXPECT_LE(e.iteration, f.iteration);
    recorded += f.events.size();
  }
  EXPECT_GT(events, 0U);
  EXPECT_EQ(recorded, events);
}

TEST(Recording, TenThousandIterationPaperRunFitsInTenMegabytes) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  RecordingWriter writer(make_recording_meta(scenario, "energy-aware", 1, 1));
  RunRequest request;
  request.seed = 1;
  run_simulation(scenario, request, [&](const Simulation& sim) { writer.observe(sim); });
  EXPECT_EQ(writer.frame_count(), 10000U);
  EXPECT_LT(writer.bytes().size(), 10'000'000U);
}

TEST(Recording, FindsTheFrameAtOrBeforeAnIteration) {
  Recording rec;
  for (std::int64_t it : {1, 10, 20, 30}) {
    RecordingFrame f;
    f.iteration = it;
    rec.frames.push_back(f);
  }
  EXPECT_EQ(rec.frame_at_iteration(0), 0U);
  EXPECT_EQ(rec.frame_at_iteration(1), 0U);
  EXPECT_EQ(rec.frame_at_iteration(19), 1U);
  EXPECT_EQ(rec.frame_at_iteration(20), 2U);
  EXPECT_EQ(rec.frame_at_iteration(1000), 3U);
}

TEST(Recording, RejectsFilesThatAreNotRecordings) {
  const Scenario scenario = make_scenario(scenario_with_obstacles(5));
  Simulation sim(scenario, "greedy", 1);
  RecordingWriter writer(make_recording_meta(scenario, "greedy", 1, 1));
  for (int k = 0; k < 5; ++k) {
    sim.step();
    writer.observe(sim);
  }
  const std::string good = writer.bytes();
  EXPECT_EQ(parse_recording(good).frames.size(), 5U);
  EXPECT_THROW(parse_recording("not a recording at all"), InputError);
  EXPECT_THROW(parse_recording(good.substr(0, good.size() - 3)), InputError);
  std::string wrong_version = good;
  wrong_version[kRecordingMagic.size()] = 9;
  EXPECT_THROW(parse_recording(wrong_version), InputError);
  EXPECT_THROW(read_recording("/nonexistent/run.rec"), InputError);
}

TEST(Recording, WritesAFileThatReadsBack) {
  const Scenario scenario = make_scenario(scenario_with_obstacles(20));
  Simulation sim(scenario, "greedy", 2);
  RecordingWriter writer(make_recording_meta(scenario, "greedy", 2, 4));
  for (int k = 0; k < 20; ++k) {
    sim.step();
    writer.observe(sim);
  }
  const auto path = std::filesystem::temp_directory_path() / "endure_recording_test.rec";
  writer.write(path.string());
  const Recording rec = read_recording(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(rec.frames.size(), 6U);  // 1, 4, 8, 12, 16, 20
  EXPECT_EQ(rec.frames[2].iteration, 8);
  const RecordingFrame now = capture_frame(sim);
  EXPECT_EQ(rec.frames.back().iteration, now.iteration);
  EXPECT_EQ(static_cast<float>(rec.frames.back().pose[3].y), static_cast<float>(now.pose[3].y));
  EXPECT_EQ(rec.frames.back().state, now.state);
}

}  // namespace
}  // namespace endure
