// Input limits (docs/reliability.md): huge counts, huge files, deep nesting and huge claims in a
// recording are refused with an InputError naming the file, the key and the limit, before any
// large allocation or long loop. File-size limits are checked on sparse files, so the tests
// write almost nothing to disk.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "endure/core/errors.hpp"
#include "endure/io/recording.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/io/sweep_toml.hpp"
#include "endure/io/toml_limits.hpp"
#include "endure/io/trace_input.hpp"
#include "endure/scenario/scenario.hpp"
#include "support/input_problems.hpp"
#include "support/temp_dir.hpp"

namespace endure {
namespace {

using test::problems_of;

class InputLimitsTest : public test::TempDirTest {
 protected:
  InputLimitsTest() : TempDirTest("endure_limits_") {}
  /// A sparse file of `bytes` bytes (nothing written but its length).
  std::string sparse(const std::string& name, std::uintmax_t bytes) const {
    const auto path = write(name, "");
    std::filesystem::resize_file(path, bytes);
    return path.string();
  }
};

// ---- scenario ----

TEST(ScenarioLimits, HugeCountsAreRefusedByValidation) {
  ScenarioDef def = paper_scenario_def();
  apply_overrides(def, {"robots.count=1000000000", "iterations=1000000000000000"});
  const std::string problems = problems_of([&] { make_scenario(def, "big.toml"); });
  EXPECT_NE(problems.find("big.toml: robots.count: must be in [1, 100000], got 1000000000"),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find("big.toml: iterations: must be in [0, 1000000000]"), std::string::npos)
      << problems;
}

TEST(ScenarioLimits, DeepDottedKeysAreRefusedBeforeParsing) {
  // Found by hand while writing the fuzz targets: toml++ nests (and frees) dotted-key tables
  // recursively, and a.a.a... 200,000 levels deep overflowed the stack (SIGSEGV).
  std::string deep = "a";
  for (int i = 0; i < 200000; ++i) deep += ".a";
  const std::string problems =
      problems_of([&] { parse_scenario_toml(deep + " = 1\n", "deep.toml"); });
  EXPECT_NE(
      problems.find("deep.toml: keys/arrays/tables nested 200000 deep (line 1); the limit is 16"),
      std::string::npos)
      << problems.substr(0, 200);
  EXPECT_NE(problems.find("(line 1); the limit is 16"), std::string::npos)
      << problems.substr(0, 200);
  const std::string header = "[" + deep + "]\nx = 1\n";
  EXPECT_NE(problems_of([&] { parse_scenario_toml(header, "h.toml"); }).find("the limit is 16"),
            std::string::npos);
}

TEST(ScenarioLimits, DottedKeysAndFloatsWithinTheLimitStillParse) {
  const ScenarioDef def = parse_scenario_toml(
      "sites.arrival_radius_m = 0.25\nobstacles.polygons = [{ vertices_m = [[-0.5, 0.5], "
      "[-0.3, 0.5], [-0.4, 0.8]] }]\n",
      "ok.toml");
  EXPECT_EQ(def.sites.arrival_radius_m, 0.25);
  ASSERT_EQ(def.obstacles.polygons.size(), 1u);
  // Dots inside a quoted key do not nest: this is one unknown key, not a nesting problem.
  const std::string problems = problems_of([&] {
    parse_scenario_toml("\"quoted.dots.a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p\" = 1\n", "q.toml");
  });
  EXPECT_NE(problems.find("unknown key"), std::string::npos) << problems;
}

TEST(ScenarioLimits, HugeListsAreRefusedWithTheirKey) {
  std::string text = "[robots]\ninitial_poses = [";
  for (std::size_t i = 0; i <= kMaxScenarioListLength; ++i) text += "[0,0,0],";
  text += "]\n";
  const std::string problems = problems_of([&] { parse_scenario_toml(text, "poses.toml"); });
  EXPECT_NE(problems.find("poses.toml: robots.initial_poses: has 100001 elements; the limit is "
                          "100000"),
            std::string::npos)
      << problems;
  std::string sites = "sites.bins = [";
  for (std::size_t i = 0; i <= kMaxScenarioListLength; ++i) sites += "{},";
  sites += "]\n";
  EXPECT_NE(problems_of([&] {
              parse_scenario_toml(sites, "bins.toml");
            }).find("bins.toml: sites.bins: has 100001 elements"),
            std::string::npos);
}

TEST(ScenarioLimits, HugeSetValuesAreRefused) {
  ScenarioDef def = paper_scenario_def();
  const std::string deep = "x=" + std::string(100, '[') + std::string(100, ']');
  EXPECT_NE(problems_of([&] {
              apply_override(def, "robots.initial_poses" + deep.substr(1));
            }).find("--set: robots.initial_poses: keys/arrays/tables nested 100"),
            std::string::npos);
}

TEST_F(InputLimitsTest, HugeScenarioFileIsRefusedWithoutReadingIt) {
  const std::string path = sparse("huge.toml", 64ull << 30);  // 64 GiB, sparse
  EXPECT_NE(problems_of([&] {
              load_scenario_file(path);
            }).find(path + ": file is 68719476736 bytes; the limit is 8388608"),
            std::string::npos);
}

// ---- sweep ----

TEST(SweepLimits, HugeExpansionsAreRefusedBeforePlanning) {
  // 1000 x 1000 x 2 = 2,000,000 runs.
  std::string text = "seeds = 1000\niterations = [10, 20]\n[grid]\ncomms.comm_range_m = [";
  for (int i = 0; i < 1000; ++i) text += std::to_string(i + 1) + ".0,";
  text += "]\n";
  EXPECT_NE(problems_of([&] {
              parse_sweep_toml(text, "s.toml", ".");
            }).find("s.toml: the sweep expands to 2000000 runs; the limit is 1000000"),
            std::string::npos);
}

TEST(SweepLimits, PointsTimesKeysAreBounded) {
  // 20,000 points (runs entries) of 100 keys each would take minutes to check.
  std::string text = "seeds = 1\niterations = 10\nset = [";
  for (int i = 0; i < 100; ++i) text += "\"seed=" + std::to_string(i) + "\",";
  text += "]\n";
  for (int i = 0; i < 20000; ++i) text += "[[runs]]\n";
  EXPECT_NE(problems_of([&] { parse_sweep_toml(text, "s.toml", "."); })
                .find("the sweep has 20000 points of up to 100 keys each (2000000 overrides to "
                      "check); the limit is 1000000"),
            std::string::npos);
}

TEST(SweepLimits, DeepNestingAndHugeTextAreRefusedBeforeParsing) {
  std::string deep = "grid";
  for (int i = 0; i < 100000; ++i) deep += ".a";
  EXPECT_NE(problems_of([&] {
              parse_sweep_toml(deep + " = [1]\n", "d.toml", ".");
            }).find("d.toml: keys/arrays/tables nested"),
            std::string::npos);
  const std::string big(kMaxSweepFileBytes + 1, '#');
  EXPECT_NE(problems_of([&] {
              parse_sweep_toml(big, "b.toml", ".");
            }).find("b.toml: input is 1048577 bytes; the limit is 1048576"),
            std::string::npos);
}

TEST(SweepLimits, LongSeedListsAreCheckedQuickly) {
  // 150,000 seeds fit in the 1 MB limit; duplicates are found with a set, not a linear search
  // (a timeout here, not a wall-time assertion, is what a regression would look like).
  std::string text = "iterations = 1\nseeds = [";
  for (int i = 0; i < 150000; ++i) text += std::to_string(i) + ",";
  text += "7]\n";
  EXPECT_NE(problems_of([&] {
              parse_sweep_toml(text, "seeds.toml", ".");
            }).find("seeds.toml: seeds[150000]: seed 7 is listed twice"),
            std::string::npos);
}

TEST_F(InputLimitsTest, HugeSweepFileIsRefusedWithoutReadingIt) {
  const std::string path = sparse("huge_sweep.toml", 1ull << 40);
  EXPECT_NE(problems_of([&] { load_sweep_file(path); }).find(path + ": file is 1099511627776"),
            std::string::npos);
}

// ---- trace input ----

TEST(TraceLimits, HugeCountsAreRefusedWithTheirKey) {
  const std::string problems = problems_of([] {
    parse_trace_input(R"({"profile": "v1", "iterations": 1000000000000000, "controller": )"
                      R"("si_position", "initial_poses": [[0, 0, 0]], "goals": [[1, 1]]})",
                      "t.json");
  });
  EXPECT_NE(problems.find("t.json: iterations: must be at most 10000000"), std::string::npos)
      << problems;
  std::string poses = "[";
  for (std::size_t i = 0; i <= kMaxTraceRobots; ++i) poses += "[0,0,0],";
  poses.back() = ']';
  const std::string many = problems_of([&] {
    parse_trace_input(R"({"profile": "v1", "iterations": 1, "controller": "si_position", )"
                      R"("initial_poses": )" +
                          poses + R"(, "goals": [[1, 1]]})",
                      "many.json");
  });
  EXPECT_NE(many.find("many.json: initial_poses: has 10001 entries; at most 10000"),
            std::string::npos)
      << many;
}

TEST_F(InputLimitsTest, HugeTraceInputIsRefusedBeforeParsing) {
  const std::string path = sparse("huge.json", 1ull << 36);
  EXPECT_NE(problems_of([&] {
              load_trace_input(path);
            }).find(path + ": file is 68719476736 bytes; the limit is 16777216"),
            std::string::npos);
  const std::string big(kMaxTraceFileBytes + 1, ' ');
  EXPECT_NE(problems_of([&] {
              parse_trace_input(big, "big.json");
            }).find("big.json: input is 16777217 bytes"),
            std::string::npos);
}

// ---- recording ----

/// A one-robot, one-site recording with one frame, built by hand.
RecordingWriter small_writer() {
  RecordingMeta meta;
  meta.scenario_name = "tiny";
  meta.iterations = 1000000000000;  // a header may claim any length: nothing is sized by it
  meta.treasure_m = {Vec2{0.5, 0.5}};
  meta.treasure_value = {1.0};
  meta.bin_m = {Vec2{-0.5, -0.5}};
  meta.station_m = {Vec2{0.0, 0.0}};
  meta.battery_capacity_pct = {100.0};
  return RecordingWriter(meta);
}

RecordingFrame small_frame() {
  RecordingFrame f;
  f.iteration = 1;
  f.pose = {Pose{0.0, 0.0, 0.0}};
  f.energy_pct = {50.0};
  f.state = {RobotState{}};
  f.task_kind = {Task::Kind::kNone};
  f.task_target = {-1};
  f.carrying = {-1};
  f.alive = {1};
  f.treasure_available = {1};
  f.stations = {RecordedStation{}};
  return f;
}

TEST(RecordingLimits, AHeaderClaimingATrillionIterationsReadsAsItIs) {
  RecordingWriter w = small_writer();
  w.add_frame(small_frame());
  const Recording rec = parse_recording(w.bytes(), "tiny.rec");
  EXPECT_EQ(rec.meta.iterations, 1000000000000);
  EXPECT_EQ(rec.frames.size(), 1u);
}

TEST(RecordingLimits, IndicesOutOfRangeAreRefused) {
  struct Case {
    const char* needle;
    void (*spoil)(RecordingFrame&);
  };
  const Case cases[] = {
      {"station occupant robot 1 out of range (there are 1)",
       [](RecordingFrame& f) { f.stations[0].occupant = 1; }},
      {"queued robot 5 out of range", [](RecordingFrame& f) { f.stations[0].queue = {5}; }},
      {"carried treasure 3 out of range", [](RecordingFrame& f) { f.carrying[0] = 3; }},
      {"task target station 2 out of range",
       [](RecordingFrame& f) {
         f.task_kind[0] = Task::Kind::kCharge;
         f.task_target[0] = 2;
       }},
      {"event bin 1 out of range",
       [](RecordingFrame& f) {
         f.events.push_back({RecordedEvent::Kind::kDelivery, 1, 0, 0, 1, 1.0});
       }},
  };
  for (const Case& c : cases) {
    RecordingWriter w = small_writer();
    RecordingFrame f = small_frame();
    c.spoil(f);
    w.add_frame(f);
    const std::string problems = problems_of([&] { parse_recording(w.bytes(), "bad.rec"); });
    EXPECT_NE(problems.find("bad.rec: not a valid endure recording: "), std::string::npos)
        << problems;
    EXPECT_NE(problems.find(c.needle), std::string::npos) << problems;
  }
}

TEST(RecordingLimits, ShortFramesForAHugeHeaderAreRefusedBeforeAllocating) {
  RecordingMeta meta;
  meta.battery_capacity_pct.assign(30000, 100.0);
  RecordingWriter w(meta);
  std::string bytes = w.bytes();
  // A frame claiming 12 bytes: far fewer than 30,000 robots need.
  bytes += std::string("\x0c\0\0\0", 4) + std::string(12, '\0');
  const std::string problems = problems_of([&] { parse_recording(bytes, "short.rec"); });
  EXPECT_NE(problems.find("frame of 12 bytes, shorter than the 690036 its header's sizes need"),
            std::string::npos)
      << problems;
}

TEST_F(InputLimitsTest, HugeRecordingIsRefusedWithoutReadingIt) {
  const std::string path = sparse("huge.rec", 1ull << 40);
  EXPECT_NE(problems_of([&] {
              read_recording(path);
            }).find(path + ": recording is 1099511627776 bytes; the limit is 2147483648"),
            std::string::npos);
}

}  // namespace
}  // namespace endure
