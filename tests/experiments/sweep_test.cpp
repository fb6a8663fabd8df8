#include "endure/experiments/sweep.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "endure/core/errors.hpp"
#include "endure/io/folder_lock.hpp"
#include "endure/io/sweep_toml.hpp"
#include "support/input_problems.hpp"
#include "support/temp_dir.hpp"

namespace endure {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGridSweep = R"(
seeds = 3
iterations = 120
[grid]
policy = ["greedy", "energy-aware"]
comms.comm_range_m = [0.6, 2.0]
)";

class SweepTest : public test::TempDirTest {
 protected:
  SweepTest() : TempDirTest("endure_sweep_") {}
  static SweepPlan plan(const char* text) {
    return plan_sweep(parse_sweep_toml(text, "s.toml", "."));
  }
};

using test::problems_of;

TEST_F(SweepTest, GridIsTheCartesianProductTimesSeeds) {
  const SweepPlan p = plan(kGridSweep);
  ASSERT_EQ(p.runs.size(), 2u * 2u * 3u);
  // Axes in key order (comms.comm_range_m, then policy.name), the last fastest, seeds innermost.
  EXPECT_EQ(p.runs[0].configuration, "comms.comm_range_m=0.6 policy.name=\"greedy\"");
  EXPECT_EQ(p.runs[3].configuration, "comms.comm_range_m=0.6 policy.name=\"energy-aware\"");
  EXPECT_EQ(p.runs[6].configuration, "comms.comm_range_m=2.0 policy.name=\"greedy\"");
  EXPECT_EQ(p.runs[2].seed, 3u);
  EXPECT_EQ(p.runs[11].index, 11u);
  EXPECT_EQ(p.runs[0].overrides,
            (std::vector<std::string>{"comms.comm_range_m=0.6", "policy.name=\"greedy\""}));
}

TEST_F(SweepTest, ListedRunsAreCrossedWithTheGrid) {
  const SweepPlan p = plan(R"(
seeds = [5, 9]
iterations = [100, 200]
set = ["robots.count=4"]
[[runs]]
name = "ea-no-deadlock"
policy = "energy-aware"
"policy.deadlock_avoidance" = false
[[runs]]
name = "greedy"
policy = "greedy"
[grid]
"safety.barrier" = [true, false]
)");
  ASSERT_EQ(p.runs.size(), 2u * 2u * 2u * 2u);
  EXPECT_EQ(p.runs[0].configuration, "ea-no-deadlock safety.barrier=true");
  EXPECT_EQ(p.runs[0].seed, 5u);
  EXPECT_EQ(p.runs[1].seed, 9u);
  EXPECT_EQ(p.runs[2].iterations, 200);
  EXPECT_EQ(p.runs[0].overrides.front(), "robots.count=4");
  EXPECT_EQ(p.runs[8].configuration, "greedy safety.barrier=true");
}

TEST_F(SweepTest, MalformedFilesNameFileKeyAndProblem) {
  EXPECT_NE(problems_of([] {
              plan("seeds = 3\niterations = 10\nbogus = 1\n");
            }).find("s.toml: bogus: unknown key"),
            std::string::npos);
  EXPECT_NE(problems_of([] {
              plan("seeds = 3\niterations = 10\n[grid]\npolicy = \"greedy\"\n");
            }).find("s.toml: grid.policy: expected a non-empty array"),
            std::string::npos);
  const std::string unknown =
      problems_of([] { plan("seeds = 3\niterations = 10\n[grid]\ncomms.range = [1.0]\n"); });
  EXPECT_NE(unknown.find("s.toml: grid.comms.range[0]"), std::string::npos) << unknown;
  const std::string invalid =
      problems_of([] { plan("seeds = 2\niterations = 10\n[grid]\n\"robots.count\" = [3, -1]\n"); });
  EXPECT_NE(invalid.find("s.toml"), std::string::npos) << invalid;
  EXPECT_NE(invalid.find("robots.count"), std::string::npos) << invalid;
  EXPECT_NE(problems_of([] { plan("iterations = 10\n"); }).find("seeds: missing"),
            std::string::npos);
  EXPECT_NE(problems_of([] {
              plan("seeds = 2\niterations = 10\n[grid\n");
            }).find("malformed TOML at line 3"),
            std::string::npos);
}

TEST_F(SweepTest, ShardsCollatedEqualTheUnshardedSweep) {
  const SweepPlan p = plan(kGridSweep);
  run_sweep(p, (dir_ / "all").string(), 2, {});
  for (std::size_t k = 0; k < 3; ++k) {
    const SweepOutcome o = run_sweep(p, (dir_ / ("s" + std::to_string(k))).string(), 1, {k, 3});
    EXPECT_EQ(o.in_shard, 4u);
    EXPECT_EQ(o.ran, 4u);
  }
  collate({(dir_ / "s2").string(), (dir_ / "s0").string(), (dir_ / "s1").string()},
          (dir_ / "merged").string());
  EXPECT_EQ(read(dir_ / "merged" / "runs.csv"), read(dir_ / "all" / "runs.csv"));
  EXPECT_EQ(read(dir_ / "merged" / "summary.csv"), read(dir_ / "all" / "summary.csv"));
}

TEST_F(SweepTest, CollateRefusesDuplicatesAndConflicts) {
  const SweepPlan p = plan(kGridSweep);
  run_sweep(p, (dir_ / "a").string(), 2, {0, 2});
  const std::string dup = problems_of([&] {
    collate({(dir_ / "a").string(), (dir_ / "a").string()}, (dir_ / "m").string());
  });
  EXPECT_NE(dup.find("duplicate"), std::string::npos) << dup;
  // A row that differs (e.g. from another binary) under the same index is a conflict.
  fs::create_directories(dir_ / "b");
  std::string text = read(dir_ / "a" / "runs.csv");
  const auto row0_end = text.find('\n', text.find("\n0,") + 1);
  text.insert(row0_end, "7");
  std::ofstream(dir_ / "b" / "runs.csv") << text;
  const std::string conflict = problems_of([&] {
    collate({(dir_ / "a").string(), (dir_ / "b").string()}, (dir_ / "m").string());
  });
  EXPECT_NE(conflict.find("conflicts"), std::string::npos) << conflict;
  EXPECT_FALSE(fs::exists(dir_ / "m"));
}

TEST_F(SweepTest, ResumeDropsATornLineAndRunsOnlyWhatIsMissing) {
  const SweepPlan p = plan(kGridSweep);
  run_sweep(p, (dir_ / "full").string(), 2, {});
  const std::string full = read(dir_ / "full" / "runs.csv");
  // Keep the header and the first 5 rows, then half of the 6th (a crash mid-write).
  std::size_t cut = 0;
  for (int k = 0; k < 6; ++k) cut = full.find('\n', cut) + 1;
  const std::size_t half = cut + (full.find('\n', cut) - cut) / 2;
  fs::create_directories(dir_ / "resumed");
  std::ofstream(dir_ / "resumed" / "runs.csv") << full.substr(0, half);
  const SweepOutcome o = run_sweep(p, (dir_ / "resumed").string(), 2, {});
  EXPECT_TRUE(o.dropped_torn_line);
  EXPECT_EQ(o.already_done, 5u);
  EXPECT_EQ(o.ran, 7u);
  EXPECT_EQ(read(dir_ / "resumed" / "runs.csv"), full);
  // Running a finished sweep again runs nothing and changes nothing.
  const SweepOutcome again = run_sweep(p, (dir_ / "resumed").string(), 2, {});
  EXPECT_EQ(again.ran, 0u);
  EXPECT_EQ(read(dir_ / "resumed" / "runs.csv"), full);
}

TEST_F(SweepTest, ResumeRefusesAnotherSweepsResults) {
  run_sweep(plan(kGridSweep), (dir_ / "x").string(), 2, {0, 4});
  const std::string other = problems_of([&] {
    run_sweep(plan("seeds = 3\niterations = 130\n[grid]\npolicy = [\"greedy\", \"energy-aware\"]\n"
                   "comms.comm_range_m = [0.6, 2.0]\n"),
              (dir_ / "x").string(), 2, {});
  });
  EXPECT_NE(other.find("is not a run of this sweep"), std::string::npos) << other;
  // Other swept keys are other columns.
  const std::string columns = problems_of([&] {
    run_sweep(
        plan("seeds = 3\niterations = 120\n[grid]\npolicy = [\"greedy\", \"energy-aware\"]\n"),
        (dir_ / "x").string(), 2, {});
  });
  EXPECT_NE(columns.find("other columns"), std::string::npos) << columns;
}

TEST_F(SweepTest, ResumeKeepsEveryCompleteRowWhereverTheLastLineIsTorn) {
  const SweepPlan p = plan(kGridSweep);
  run_sweep(p, (dir_ / "full").string(), 2, {});
  const std::string full = read(dir_ / "full" / "runs.csv");
  const std::size_t last_start = full.rfind('\n', full.size() - 2) + 1;
  // Torn after one byte, in the middle, and just before the final line end (all fields there).
  for (const std::size_t keep : {last_start + 1, (last_start + full.size()) / 2, full.size() - 1}) {
    const fs::path dir = dir_ / ("torn" + std::to_string(keep));
    fs::create_directories(dir);
    std::ofstream(dir / "runs.csv") << full.substr(0, keep);
    const SweepOutcome o = run_sweep(p, dir.string(), 2, {});
    EXPECT_TRUE(o.dropped_torn_line) << keep;
    EXPECT_EQ(o.already_done, 11u) << keep;
    EXPECT_EQ(o.ran, 1u) << keep;
    EXPECT_EQ(read(dir / "runs.csv"), full) << keep;
  }
}

TEST_F(SweepTest, AFolderLockedByAnotherWriterIsRefusedNamingIt) {
  const SweepPlan p = plan(kGridSweep);
  fs::create_directories(dir_ / "x");
  {
    const FolderLock held((dir_ / "x").string());
    const std::string refused = problems_of([&] { run_sweep(p, (dir_ / "x").string(), 2, {}); });
    EXPECT_NE(refused.find("pid " + std::to_string(::getpid()) + " on host"), std::string::npos)
        << refused;
    EXPECT_FALSE(fs::exists(dir_ / "x" / "runs.csv"));
    const std::string collating = problems_of([&] { collate({}, (dir_ / "x").string()); });
    EXPECT_NE(collating.find("another endure process"), std::string::npos) << collating;
  }
  // Released when its holder goes: the sweep then runs.
  EXPECT_EQ(run_sweep(p, (dir_ / "x").string(), 2, {}).ran, 12u);
}

TEST_F(SweepTest, AShortWriteLeavesOnlyWholeRows) {
  const fs::path csv = dir_ / "runs.csv";
  const std::vector<std::string> header = runs_csv_header({}, {"m"});
  RunsCsvAppender appender(csv.string(), header, 0);
  std::vector<std::string> row(header.size(), "1");
  appender.append(row);
  const std::string before = read(csv);
  // A file-size limit stands in for a full disk: the next row can only be half written.
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = before.size() + csv_line(row).size() / 2;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  EXPECT_THROW(appender.append(row), std::runtime_error);
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(read(csv), before);
  appender.append(row);
  EXPECT_EQ(read(csv), before + csv_line(row));
}

TEST_F(SweepTest, RunsCsvHasOneColumnPerSweptKeyWithItsPlainValue) {
  const SweepPlan p = plan(kGridSweep);
  EXPECT_EQ(p.parameters, (std::vector<std::string>{"comms.comm_range_m", "policy.name"}));
  run_sweep(p, (dir_ / "x").string(), 2, {});
  const CsvTable t = read_runs_csv((dir_ / "x" / "runs.csv").string(), false).table;
  // Right after the identity columns, before the metrics.
  ASSERT_GT(t.header.size(), kRunIdentityColumns.size() + 2);
  EXPECT_EQ(t.header[kRunIdentityColumns.size()], "comms.comm_range_m");
  EXPECT_EQ(t.header[kRunIdentityColumns.size() + 1], "policy.name");
  const std::size_t range = t.column("comms.comm_range_m");
  const std::size_t policy = t.column("policy.name");
  EXPECT_EQ(t.rows.front()[range], "0.6");
  EXPECT_EQ(t.rows.front()[policy], "greedy");  // no TOML quotes
  EXPECT_EQ(t.rows.back()[range], "2");
  EXPECT_EQ(t.rows.back()[policy], "energy-aware");
  // The label stays as it was.
  EXPECT_EQ(t.rows.front()[t.column("configuration")],
            "comms.comm_range_m=0.6 policy.name=\"greedy\"");
  // summary.csv summarises metrics only, not the parameter columns.
  const std::string summary = read(dir_ / "x" / "summary.csv");
  EXPECT_EQ(summary.find(",comms.comm_range_m,"), std::string::npos) << summary;
  EXPECT_NE(summary.find(",treasures_delivered,"), std::string::npos);
  // The Markdown table: fixed notation, no exponents, and a warning for 3 seeds.
  const std::string md = read(dir_ / "x" / "summary.md");
  EXPECT_EQ(md.find("e+"), std::string::npos) << md;
  EXPECT_NE(md.find("Warning: only 3 seeds"), std::string::npos) << md;
}

TEST_F(SweepTest, ListedRunsAndUnsetKeysGetTheirEffectiveValue) {
  const SweepPlan p = plan(R"(
seeds = 1
iterations = 10
[[runs]]
name = "a"
"comms.comm_range_m" = 0.5
[[runs]]
name = "b"
policy = "greedy"
)");
  EXPECT_EQ(p.parameters, (std::vector<std::string>{"comms.comm_range_m", "policy.name"}));
  const auto a = parameter_values(p.base, p.runs[0], p.parameters);
  const auto b = parameter_values(p.base, p.runs[1], p.parameters);
  EXPECT_EQ(a[0].second, "0.5");
  EXPECT_EQ(a[1].second, plain_value(p.base, "policy.name"));  // the base's, not empty
  EXPECT_EQ(b[0].second, plain_value(p.base, "comms.comm_range_m"));
  EXPECT_EQ(b[1].second, "greedy");
  EXPECT_EQ(plain_value(p.base, "safety.barrier"), "true");
}

TEST_F(SweepTest, SummariesSkipEmptyCellsAndCountWhatIsLeft) {
  CsvTable runs{runs_csv_header({}, {"first_death_s"}), {}};
  for (const char* value : {"10", "", "20", ""}) {
    std::vector<std::string> row(runs.header.size(), "x");
    row[0] = "0";
    row[runs.column("configuration")] = "c";
    row[runs.column("iterations")] = "100";
    row.back() = value;
    runs.rows.push_back(row);
  }
  const std::string csv = summary_csv(runs);
  EXPECT_NE(csv.find("c,100,2,first_death_s,15,"), std::string::npos) << csv;
  runs.rows.resize(1);
  runs.rows[0].back() = "";
  EXPECT_NE(summary_csv(runs).find("c,100,0,first_death_s,,,,"), std::string::npos)
      << summary_csv(runs);
}

TEST(Shard, Parses) {
  const Shard s = parse_shard("2/5");
  EXPECT_EQ(s.k, 2u);
  EXPECT_EQ(s.count, 5u);
  EXPECT_TRUE(s.contains(7));
  EXPECT_FALSE(s.contains(8));
  EXPECT_THROW(parse_shard("5/5"), InputError);
  EXPECT_THROW(parse_shard("1"), InputError);
  EXPECT_THROW(parse_shard("a/b"), InputError);
}

}  // namespace
}  // namespace endure
