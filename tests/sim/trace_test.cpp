#include "endure/sim/trace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/io/trace_input.hpp"
#include "endure/motion/robotarium.hpp"

namespace endure {

namespace {

const std::string kDataDir = std::string(ENDURE_SOURCE_DIR) + "/tests/data/trace/";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trace_csv(const TraceInput& input) {
  std::ostringstream csv;
  run_trace(input, csv);
  return csv.str();
}

// The problems of the InputError that parsing `json` throws, joined; "" if it does not throw.
std::string parse_errors(const std::string& json) {
  try {
    parse_trace_input(json, "in.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A valid input with `extra` spliced into the object (e.g. a replaced key).
std::string input_with(const std::string& poses, const std::string& goals,
                       const std::string& iterations = "10", const std::string& extra = "") {
  return R"({"profile": "v1", "controller": "si_position", "iterations": )" + iterations +
         R"(, "initial_poses": )" + poses + R"(, "goals": )" + goals + extra + "}";
}

const std::string kOnePose = "[[0, 0, 0]]";
const std::string kOneGoal = "[[0.5, 0.5]]";

}  // namespace

// Golden files from tests/data/trace/reference.py, an independent numpy re-implementation in the
// Python simulator's operation order: the C++ trace must agree to the last bit.
class TraceGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(TraceGolden, MatchesNumpyReferenceBitForBit) {
  const std::string name = GetParam();
  const TraceInput input = load_trace_input(kDataDir + name + ".json");
  const std::string expected = read_text(kDataDir + name + ".csv");
  ASSERT_FALSE(expected.empty());
  const std::string actual = trace_csv(input);
  if (actual == expected) return;
  std::istringstream a(actual), e(expected);
  std::string la, le;
  for (int line = 1; std::getline(e, le); ++line) {
    std::getline(a, la);
    ASSERT_EQ(la, le) << name << ".csv line " << line;
  }
  FAIL() << "output has extra lines";
}

INSTANTIATE_TEST_SUITE_P(Profiles, TraceGolden,
                         ::testing::Values("v1_si_position", "v1_unicycle_position",
                                           "v2_si_position", "v2_unicycle_position"));

TEST(Trace, WritesHeaderAndOneRowPerRobotPerStep) {
  TraceInput input =
      parse_trace_input(input_with("[[0, 0, 0], [1, 0, 3]]", "[[1, 0], [0, 0]]", "3"), "in.json");
  const std::string csv = trace_csv(input);
  EXPECT_EQ(csv.rfind("iteration,robot,x,y,theta\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 2);
  EXPECT_NE(csv.find("\n3,1,"), std::string::npos);
  input.iterations = 0;
  EXPECT_EQ(trace_csv(input), "iteration,robot,x,y,theta\n");
}

TEST(Trace, RobotsReachTheirGoalsWithEitherController) {
  // 30 s of simulated time; the v1 CLF controller spirals in slowly, hence 0.1 m.
  for (const char* profile : {"v1", "v2"}) {
    for (const char* controller : {"si_position", "unicycle_position"}) {
      const std::string json = std::string(R"({"profile": ")") + profile + R"(", "controller": ")" +
                               controller +
                               R"(", "iterations": 900, "initial_poses": [[-1, -0.5, 2.5], )"
                               R"([1, 0.5, -1]], "goals": [[0.5, 0.2], [-0.8, 0.3]]})";
      const TraceInput input = parse_trace_input(json, "in.json");
      std::istringstream csv(trace_csv(input));
      std::string line, last0, last1;
      while (std::getline(csv, line)) {
        if (line.rfind("900,0,", 0) == 0) last0 = line;
        if (line.rfind("900,1,", 0) == 0) last1 = line;
      }
      double x = 0, y = 0, th = 0;
      ASSERT_EQ(std::sscanf(last0.c_str(), "900,0,%lf,%lf,%lf", &x, &y, &th), 3);
      EXPECT_TRUE(at_position({x, y}, {0.5, 0.2}, 0.1)) << profile << " " << controller;
      ASSERT_EQ(std::sscanf(last1.c_str(), "900,1,%lf,%lf,%lf", &x, &y, &th), 3);
      EXPECT_TRUE(at_position({x, y}, {-0.8, 0.3}, 0.1)) << profile << " " << controller;
    }
  }
}

TEST(Trace, BarrierKeepsAHeadOnPairApart) {
  // Two robots swap places head on; without the barrier their bodies overlap on the way.
  const std::string base = R"({"profile": "v1", "controller": "si_position", "iterations": 400,
      "initial_poses": [[-0.6, 0.0, 0.0], [0.6, 0.001, 3.14159]],
      "goals": [[0.6, 0.0], [-0.6, 0.0]], "barrier": )";
  for (const char* barrier : {"\"none\"", "\"unicycle_with_boundary\""}) {
    const TraceInput input = parse_trace_input(base + barrier + "}", "in.json");
    std::vector<Pose> poses = input.initial_poses;
    std::istringstream csv(trace_csv(input));
    std::string line;
    std::getline(csv, line);
    double closest = 1e9;
    while (std::getline(csv, line)) {
      long long k = 0;
      int robot = 0;
      Pose p;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lld,%d,%lf,%lf,%lf", &k, &robot, &p.x, &p.y, &p.theta),
                5);
      poses[static_cast<std::size_t>(robot)] = p;
      if (robot == 1)
        closest = std::min(closest, distance(poses[0].position(), poses[1].position()));
    }
    if (std::string(barrier) == "\"none\"") {
      EXPECT_LT(closest, 0.05);
    } else {
      EXPECT_GT(closest, 0.15);  // Ds = 0.17 between look-ahead points, minus a little slack
    }
  }
}

TEST(Trace, TheBarrierTakesTheLargestAcceptedTeamStackedOnOnePoint) {
  // kMaxTraceBarrierRobots robots within 2 cm of each other: every pair is a candidate row.
  // One exact QP over them would hold about 500,000 rows of 2000 variables (8 GB); the
  // clustered barrier solves them robot by robot, each against its nearest neighbours.
  std::string poses = "[", goals = "[";
  for (std::size_t i = 0; i < kMaxTraceBarrierRobots; ++i) {
    const double a = 0.001 * static_cast<double>(i);
    poses += (i ? ", [" : "[") + std::to_string(0.01 * std::cos(a * 7.0)) + ", " +
             std::to_string(0.01 * std::sin(a * 11.0)) + ", " + std::to_string(a) + "]";
    goals += (i ? ", [" : "[") + std::to_string(1.2 * std::cos(a * 6.0)) + ", " +
             std::to_string(0.7 * std::sin(a * 6.0)) + "]";
  }
  const TraceInput input = parse_trace_input(
      R"({"profile": "v2", "controller": "si_position", "barrier": "unicycle_with_boundary", "iterations": 2, "initial_poses": )" +
          poses + "], \"goals\": " + goals + "]}",
      "in.json");
  const std::string csv = trace_csv(input);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'),
            static_cast<std::ptrdiff_t>(1 + 2 * kMaxTraceBarrierRobots));
  EXPECT_EQ(csv.find("nan"), std::string::npos);
}

TEST(TraceInput, ParsesEveryKey) {
  const TraceInput in = parse_trace_input(
      R"({"profile": "v2", "iterations": 7, "controller": "unicycle_position",
          "barrier": "unicycle_with_boundary", "initial_poses": [[1, 2, 0.5]], "goals": [[3, 4]]})",
      "in.json");
  EXPECT_EQ(in.profile_name, "v2");
  EXPECT_EQ(in.profile.version, RobotariumVersion::kV2);
  EXPECT_EQ(in.iterations, 7);
  EXPECT_EQ(in.controller, TraceController::kUnicyclePosition);
  EXPECT_EQ(in.barrier, TraceBarrier::kUnicycleWithBoundary);
  ASSERT_EQ(in.initial_poses.size(), 1u);
  EXPECT_EQ(in.initial_poses[0], (Pose{1, 2, 0.5}));
  EXPECT_EQ(in.goals[0], (Vec2{3, 4}));
  EXPECT_EQ(parse_trace_input(input_with(kOnePose, kOneGoal), "in.json").barrier,
            TraceBarrier::kNone);  // barrier defaults to "none"
}

TEST(TraceInput, RejectsMissingAndMalformedFiles) {
  try {
    load_trace_input(kDataDir + "does_not_exist.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.json: no such file"), std::string::npos);
  }
  const std::string bad = parse_errors(R"({"profile": "v1", )");
  EXPECT_NE(bad.find("in.json: malformed JSON"), std::string::npos) << bad;
  EXPECT_NE(parse_errors("[1, 2]").find("must be a JSON object"), std::string::npos);
}

TEST(TraceInput, NamesTheKeyOfEveryProblem) {
  EXPECT_NE(parse_errors(input_with(kOnePose, kOneGoal, "10", R"(, "gaols": 1)"))
                .find("in.json: gaols: unknown key"),
            std::string::npos);
  EXPECT_NE(parse_errors(input_with(kOnePose, kOneGoal, "\"ten\""))
                .find("iterations: must be an integer"),
            std::string::npos);
  EXPECT_NE(
      parse_errors(input_with(kOnePose, kOneGoal, "2.5")).find("iterations: must be an integer"),
      std::string::npos);
  EXPECT_NE(
      parse_errors(input_with(kOnePose, kOneGoal, "-1")).find("iterations: must not be negative"),
      std::string::npos);
  EXPECT_NE(
      parse_errors(input_with(kOnePose, kOneGoal, "10000001")).find("iterations: must be at most"),
      std::string::npos);
  EXPECT_NE(parse_errors(input_with("[[0, 0, 0], [1, 1, 0], [0, 1, \"a\"]]", "[[0,0],[1,1],[2,2]]"))
                .find("initial_poses[2][2]: must be a finite number"),
            std::string::npos);
  EXPECT_NE(parse_errors(input_with("[[0, 0, 1e999]]", kOneGoal))
                .find("in.json: number is not a finite double"),
            std::string::npos);
  EXPECT_NE(parse_errors(input_with("[[0, 0]]", kOneGoal))
                .find("initial_poses[0]: must be an array [x, y, theta]"),
            std::string::npos);
  EXPECT_NE(parse_errors(input_with("[[0, 0, 0], [1, 1, 0]]", kOneGoal))
                .find("goals: has 1 entries but initial_poses has 2"),
            std::string::npos);
  const std::string wrong_profile =
      parse_errors(R"({"profile": "v3", "controller": 5, "iterations": 1,
                       "initial_poses": [[0,0,0]], "goals": [[0,0]]})");
  EXPECT_NE(wrong_profile.find("profile: must be one of \"v1\", \"v2\""), std::string::npos);
  EXPECT_NE(wrong_profile.find("controller: must be one of"), std::string::npos);  // both reported
  EXPECT_NE(parse_errors(R"({"profile": "v1"})").find("initial_poses: missing"), std::string::npos);
}

TEST(TraceInput, RejectsMoreThan10000Robots) {
  std::string poses = "[", goals = "[";
  for (int i = 0; i < 10001; ++i) {
    poses += i ? ",[0,0,0]" : "[0,0,0]";
    goals += i ? ",[0,0]" : "[0,0]";
  }
  const std::string errors = parse_errors(input_with(poses + "]", goals + "]"));
  EXPECT_NE(errors.find("initial_poses: has 10001 entries; at most 10000"), std::string::npos);
}

}  // namespace endure
