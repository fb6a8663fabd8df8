// docs/recording-format.md is the contract: a reader written from that page alone (below, sharing
// no code with io/recording.cpp) must decode what RecordingWriter writes, field for field.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "endure/io/recording.hpp"
#include "endure/metrics/run.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"

namespace {

// Little-endian reads at a cursor, as the page says: "All integers are little-endian".
struct Bytes {
  const std::string& s;
  std::size_t at = 0;
  std::uint64_t uint(int n) {
    EXPECT_LE(at + static_cast<std::size_t>(n), s.size()) << "read past the end";
    std::uint64_t v = 0;
    for (int k = 0; k < n && at < s.size(); ++k)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at++])) << (8 * k);
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(uint(2)); }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
  std::int64_t i64() { return static_cast<std::int64_t>(uint(8)); }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(uint(8)); }
};

struct DocRobot {
  float x, y, theta, energy;
  std::uint8_t state, task_kind, alive;
  std::int16_t task_target, carrying;
};

struct DocFrame {
  std::int64_t iteration = 0;
  std::vector<DocRobot> robots;
  std::int64_t treasures_delivered = 0;
  double value_delivered = 0;
  std::uint32_t deaths = 0;
};

// What the simulation looked like at each recorded iteration, for comparison.
struct Truth {
  std::int64_t iteration;
  std::vector<endure::Pose> pose;
  std::vector<double> energy;
  std::vector<std::uint8_t> state;
  std::int64_t treasures_delivered;
  double value_delivered;
};

TEST(RecordingFormat, AReaderWrittenFromThisPageReadsTheWritersBytes) {
  endure::ScenarioDef def = endure::paper_scenario_def();
  def.iterations = 40;
  const endure::Scenario scenario = endure::make_scenario(def);
  endure::RecordingWriter writer(endure::make_recording_meta(scenario, "energy-aware", 1, 4));
  std::vector<Truth> truth;
  endure::RunRequest request;
  request.seed = 1;
  endure::run_simulation(scenario, request, [&](const endure::Simulation& sim) {
    writer.observe(sim);
    const endure::WorldState& w = sim.world();
    if (w.iteration == 1 || w.iteration % 4 == 0) {
      Truth t{w.iteration, w.robots.pose,         w.robots.energy_pct,
              {},          w.treasures_delivered, w.treasure_value_delivered};
      for (auto st : w.robots.state) t.state.push_back(static_cast<std::uint8_t>(st));
      truth.push_back(t);
    }
  });
  const std::string file = writer.bytes();

  // Header.
  Bytes b{file};
  ASSERT_EQ(file.substr(0, 8), std::string("ENDUREC\n"));
  b.at = 8;
  EXPECT_EQ(b.u32(), 1u);
  const std::uint32_t json_length = b.u32();
  const auto meta = nlohmann::json::parse(file.substr(b.at, json_length));
  b.at += json_length;
  EXPECT_EQ(meta["format"], "endure-recording");
  const std::uint32_t n = b.u32();
  const std::uint32_t t = b.u32();
  const std::uint32_t s = b.u32();
  EXPECT_EQ(n, meta["battery_capacity_pct"].size());
  EXPECT_EQ(t, meta["treasures_m"].size());
  EXPECT_EQ(s, meta["stations_m"].size());
  ASSERT_EQ(n, 5u);

  // Frames until the end of the file.
  std::vector<DocFrame> frames;
  while (b.at < file.size()) {
    const std::uint32_t length = b.u32();
    const std::size_t start = b.at;
    DocFrame f;
    f.iteration = b.i64();
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::size_t robot_start = b.at;
      DocRobot r{};
      r.x = b.f32();
      r.y = b.f32();
      r.theta = b.f32();
      r.energy = b.f32();
      r.state = b.u8();
      r.task_kind = b.u8();
      r.task_target = b.i16();
      r.carrying = b.i16();
      r.alive = b.u8();
      EXPECT_EQ(b.at - robot_start, 23u) << "a robot record is 23 bytes";
      EXPECT_LE(r.state, 8);
      EXPECT_LE(r.task_kind, 2);
      EXPECT_LE(r.alive, 1);
      f.robots.push_back(r);
    }
    for (std::uint32_t k = 0; k < t; ++k) EXPECT_LE(b.u8(), 1);
    for (std::uint32_t k = 0; k < s; ++k) {
      const std::int16_t occupant = b.i16();
      EXPECT_GE(occupant, -1);
      EXPECT_LE(b.u8(), 1);
      const std::uint16_t queue = b.u16();
      for (std::uint16_t q = 0; q < queue; ++q) EXPECT_LT(b.i16(), static_cast<int>(n));
    }
    const std::uint32_t edges = b.u32();
    for (std::uint32_t e = 0; e < edges; ++e) {
      const std::uint16_t i = b.u16();
      const std::uint16_t j = b.u16();
      EXPECT_LT(i, j);
      EXPECT_LT(j, n);
    }
    const std::uint32_t events = b.u32();
    for (std::uint32_t e = 0; e < events; ++e) {
      const std::size_t event_start = b.at;
      EXPECT_LE(b.u8(), 4);  // kind
      const std::int64_t iteration = b.i64();
      EXPECT_LE(iteration, f.iteration);
      b.i16();  // robot
      b.i16();  // treasure
      b.i16();  // bin
      b.f32();  // value
      EXPECT_EQ(b.at - event_start, 19u);
    }
    f.treasures_delivered = b.i64();
    f.value_delivered = b.f64();
    f.deaths = b.u32();
    ASSERT_EQ(b.at - start, length) << "frame at iteration " << f.iteration;
    frames.push_back(f);
  }
  EXPECT_EQ(b.at, file.size());

  // Every frame is the simulation at that iteration.
  ASSERT_EQ(frames.size(), truth.size());
  ASSERT_EQ(frames.size(), 11u);  // iteration 1, then 4, 8, ..., 40
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].iteration, truth[k].iteration);
    for (std::uint32_t i = 0; i < n; ++i) {
      EXPECT_EQ(frames[k].robots[i].x, static_cast<float>(truth[k].pose[i].x));
      EXPECT_EQ(frames[k].robots[i].y, static_cast<float>(truth[k].pose[i].y));
      EXPECT_EQ(frames[k].robots[i].theta, static_cast<float>(truth[k].pose[i].theta));
      EXPECT_EQ(frames[k].robots[i].energy, static_cast<float>(truth[k].energy[i]));
      EXPECT_EQ(frames[k].robots[i].state, truth[k].state[i]);
    }
    EXPECT_EQ(frames[k].treasures_delivered, truth[k].treasures_delivered);
    EXPECT_EQ(frames[k].value_delivered, truth[k].value_delivered);
  }
}

}  // namespace
