// The endure binary as a user runs it: exit codes, output, and no partial output on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace {

using Result = endure::test::CliResult;

Result run(const std::string& args) {
  return endure::test::run_cli(args);
}

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::path(testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  return dir.string();
}

TEST(Cli, RunJsonHasTheDocumentedKeys) {
  const Result r = run("run --policy greedy --iterations 300 --seed 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"alive_robots_end", "alive_robots_mean", "distance_m", "go_to_charger_s", "charging_s",
        "wait_for_charger_s", "treasures_delivered", "treasure_value_delivered", "deaths",
        "collisions", "iterations", "policy", "seed", "messages_sent", "auction_rounds",
        "deadlocks_detected", "deadlocks_resolved", "disconnected_s", "min_robot_distance_m"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["iterations"], 300);
  EXPECT_EQ(j["seed"], 4);
  EXPECT_EQ(j["policy"], "greedy");
}

TEST(Cli, TimeseriesHasEveryRobotEveryKIterations) {
  const std::string dir = temp_dir("cli_timeseries");
  std::filesystem::create_directories(dir);
  const Result r = run("run --iterations 30 --set robots.count=3 --timeseries " + dir +
                       "/ts.csv --timeseries-every 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir + "/ts.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u + 3u * 3u);
  EXPECT_EQ(lines[0], "iteration,time_s,robot,x_m,y_m,theta_rad,energy_pct,state,task,task_site");
  EXPECT_EQ(lines[1].rfind("10,0.33,0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[9].rfind("30,", 0), 0u) << lines[9];
  EXPECT_NE(lines[9].find(",2,"), std::string::npos) << lines[9];
  std::filesystem::remove_all(dir);
}

TEST(Cli, RunPrintsATableByDefault) {
  const Result r = run("run --iterations 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("treasures_delivered"), std::string::npos);
  EXPECT_NE(r.out.find("policy energy-aware"), std::string::npos);
}

TEST(Cli, RunOpensWithAHeadlineThenRoundedDetails) {
  const Result r = run(
      "run --iterations 1000 --set robots.initial_energy_pct=2 --set robots.static_drain_pct=0.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The headline block comes before the table, in this order.
  std::size_t at = 0;
  for (const char* line : {"\n  alive ", "\n  deaths ", "\n  treasures ", "\n  value ",
                           "\n  value per minute ", "\n  of the bound ", "\nmetric "}) {
    const std::size_t found = r.out.find(line, at);
    ASSERT_NE(found, std::string::npos) << line << " in\n" << r.out;
    at = found;
  }
  EXPECT_NE(r.out.find("(first at "), std::string::npos) << r.out;
  // No float noise (102.26700000000001) and no exponents anywhere.
  EXPECT_FALSE(std::regex_search(r.out, std::regex("[0-9]\\.[0-9]{5,}"))) << r.out;
  EXPECT_FALSE(std::regex_search(r.out, std::regex("[0-9]e[+-][0-9]"))) << r.out;
}

TEST(Cli, SameSeedSameOutput) {
  const Result a = run("run --iterations 400 --seed 9 --json");
  const Result b = run("run --iterations 400 --seed 9 --json");
  ASSERT_EQ(a.exit_code, 0);
  EXPECT_EQ(a.out, b.out);
}

TEST(Cli, OutWritesSummaryRobotsCsvAndScenario) {
  const std::string dir = temp_dir("cli_out");
  const Result r = run("run --iterations 200 --set robots.count=3 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/robots.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/scenario.toml"));
  std::ifstream csv(dir + "/robots.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1 + 3);
  // The written scenario runs again to the same result.
  const Result again = run("run " + dir + "/scenario.toml --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto first = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  EXPECT_EQ(nlohmann::json::parse(again.out)["world_hash"], first["world_hash"]);
}

TEST(Cli, BadInputExitsTwoNamingTheProblemAndWritesNothing) {
  const std::string dir = temp_dir("cli_bad");
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"run /no/such/file.toml", "/no/such/file.toml"},
      {"run --set robots.count=-3", "robots.count"},
      {"run --set robots.cuont=3", "robots.cuont"},
      {"run --set robots.count=\\\"many\\\"", "robots.count"},
      {"run --set sites.stations[1].position_m=[5,5]", "sites.stations[1].position_m"},
      {"run --set dt_s=nan", "dt_s"},
      {"run --policy nosuch", "policy.name"},
      {"run --no-such-flag", "no-such-flag"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args + " --out " + dir);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_FALSE(std::filesystem::exists(dir)) << c.args;
  }
}

TEST(Cli, MalformedTomlNamesTheFileAndLine) {
  const std::string path = testing::TempDir() + "malformed.toml";
  std::ofstream(path) << "[robots]\ncount = = 3\n";
  const Result r = run("run " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
}

TEST(Cli, TraceWritesCsvForARobotariumScript) {
  const std::string path = testing::TempDir() + "trace_in.json";
  std::ofstream(path) << R"({"profile": "v1", "iterations": 3, "controller": "si_position",
    "barrier": "unicycle_with_boundary", "initial_poses": [[0, 0, 0], [0.5, 0, 3.14]],
    "goals": [[0.5, 0], [0, 0]]})";
  const Result r = run("trace " + path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("iteration,robot,x,y,theta\n", 0), 0u);
  int rows = 0;
  for (char ch : r.out) rows += ch == '\n';
  EXPECT_EQ(rows, 1 + 3 * 2);
}

/// A sparse file of `bytes` bytes in the test's temp dir (no disk space used).
std::string sparse_file(const std::string& name, std::uintmax_t bytes) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path).close();
  std::filesystem::resize_file(path, bytes);
  return path;
}

TEST(Cli, HugeInputsAreRefusedWithExitTwoAndTheLimit) {
  // Input limits (docs/reliability.md): each must be refused quickly, not run out of memory.
  const std::string deep_path = testing::TempDir() + "deep.toml";
  {
    std::ofstream out(deep_path);
    out << "a";
    for (int i = 0; i < 100000; ++i) out << ".a";
    out << " = 1\n";
  }
  const std::string sweep_path = testing::TempDir() + "huge_sweep.toml";
  std::ofstream(sweep_path) << "seeds = 1000000\niterations = [1, 2]\n";
  const std::string huge_toml = sparse_file("huge.toml", 1ull << 40);
  const std::string huge_rec = sparse_file("huge.rec", 1ull << 40);
  const std::string huge_json = sparse_file("huge.json", 1ull << 40);
  const std::string out_dir = temp_dir("cli_huge");
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"run --iterations 1000000000000000",
       "--iterations: '1000000000000000' must be a whole number in 0..1000000000"},
      {"run --set robots.count=1000000000", "robots.count: must be in [1, 100000]"},
      {"run " + deep_path, deep_path + ": keys/arrays/tables nested"},
      {"run " + huge_toml, huge_toml + ": file is 1099511627776 bytes; the limit is 8388608"},
      {"sweep " + sweep_path + " --out " + out_dir,
       "the sweep expands to 2000000 runs; the limit is 1000000"},
      {"render " + huge_rec + " -o " + out_dir + "/f.png",
       huge_rec + ": recording is 1099511627776 bytes; the limit is 2147483648"},
      {"view " + huge_rec + " -o " + out_dir + "/v.html", huge_rec + ": recording is"},
      {"trace " + huge_json, huge_json + ": file is 1099511627776 bytes; the limit is 16777216"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_FALSE(std::filesystem::exists(out_dir)) << c.args;
  }
}

}  // namespace

namespace {

TEST(Cli, OverflowingOrMalformedSeedsAreRefusedNotClamped) {
  for (const char* seed : {"99999999999999999999999", "-3", "12x"}) {
    const Result r = run(std::string("run --iterations 10 --json --seed ") + seed);
    EXPECT_EQ(r.exit_code, 2) << seed;
    EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << seed;
  }
  EXPECT_EQ(run("run --iterations 10 --json --seed 9223372036854775807").exit_code, 0);
  EXPECT_EQ(run("bench --robots 5 --seconds 0 --seed 99999999999999999999999").exit_code, 2);
}

}  // namespace

namespace endure {
namespace {

TEST(CliAnalyze, JsonGivesFeasibilityAndBoundsAndRunReportsTheFraction) {
  const endure::test::CliResult a = endure::test::run_cli("analyze --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto budget = nlohmann::json::parse(a.out);
  EXPECT_EQ(budget["feasible"], true);
  EXPECT_EQ(budget["sustainable_robots"], 5);
  EXPECT_EQ(budget["per_robot"].size(), 5u);
  const double bound = budget["value_bound"]["bound"];
  EXPECT_GT(bound, 0.0);

  const endure::test::CliResult r = endure::test::run_cli("run --iterations 600 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto run = nlohmann::json::parse(r.out);
  const double value = run["treasure_value_delivered"];
  // The run's bound is for its own 600 iterations, below the 10000-iteration one.
  EXPECT_LT(run["value_bound"].get<double>(), bound);
  EXPECT_DOUBLE_EQ(run["value_fraction_of_bound"].get<double>(),
                   value / run["value_bound"].get<double>());
  EXPECT_LE(value, run["value_bound"].get<double>());
  EXPECT_EQ(r.err.find("warning"), std::string::npos);
}

TEST(CliAnalyze, AnUnsustainableTeamIsReportedAndRunWarns) {
  const std::string literal = std::string(ENDURE_SOURCE_DIR) + "/scenarios/paper-literal.toml";
  const endure::test::CliResult a = endure::test::run_cli("analyze " + literal);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("feasible           no"), std::string::npos) << a.out;
  const endure::test::CliResult r =
      endure::test::run_cli("run " + std::string(ENDURE_SOURCE_DIR) +
                            "/scenarios/suite/crowd-50.toml --iterations 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: this scenario can keep at most 9 of its 50 robots"),
            std::string::npos)
      << r.err;
}

TEST(CliAnalyze, BadInputExitsTwo) {
  const endure::test::CliResult r = endure::test::run_cli("analyze --set robots.count=-3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("robots.count"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace endure
