// The CLI end to end (ENDURE_CLI is the built binary): exit codes, nothing written on bad input,
// a real kill -9 in the middle of a sweep, and --jobs independence of every output file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "endure/io/results_csv.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

class SweepCliTest : public endure::test::TempDirTest {
 protected:
  SweepCliTest() : TempDirTest("endure_sweep_cli_") {}
  /// Runs the CLI with `args`; returns its exit code, stderr into `err`.
  int cli(const std::string& args, std::string* err = nullptr) const {
    const fs::path err_file = dir_ / "stderr.txt";
    // Figures are tested in tests/python/test_plot.py; here they would only cost time.
    const bool draws = args.rfind("sweep ", 0) == 0 || args.rfind("collate ", 0) == 0 ||
                       args.rfind("reproduce ", 0) == 0;
    const std::string cmd = std::string(ENDURE_CLI) + " " + args + (draws ? " --no-figures" : "") +
                            " > " + (dir_ / "stdout.txt").string() + " 2> " + err_file.string();
    const int status = std::system(cmd.c_str());
    if (err) *err = read(err_file);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static std::size_t lines(const fs::path& p) {
    const std::string s = read(p);
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
  }
};

// Long enough that a kill lands mid-sweep: 80 runs, one at a time.
constexpr const char* kSlowSweep = R"(
seeds = 40
iterations = 1500
[grid]
policy = ["greedy", "energy-aware"]
)";

TEST_F(SweepCliTest, MalformedSweepExitsTwoAndWritesNothing) {
  const fs::path bad =
      write("bad.toml", "seeds = 3\niterations = 10\n[grid]\n\"comms.nope\" = [1]\n");
  std::string err;
  EXPECT_EQ(cli("sweep " + bad.string() + " --out " + (dir_ / "out").string(), &err), 2);
  EXPECT_NE(err.find("bad.toml"), std::string::npos) << err;
  EXPECT_NE(err.find("grid.comms.nope"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  const fs::path syntax = write("syntax.toml", "seeds = [1, 2\n");
  EXPECT_EQ(cli("sweep " + syntax.string() + " --out " + (dir_ / "out").string(), &err), 2);
  EXPECT_NE(err.find("malformed TOML"), std::string::npos) << err;
  EXPECT_EQ(
      cli("sweep " + (dir_ / "missing.toml").string() + " --out " + (dir_ / "out").string(), &err),
      2);
  EXPECT_NE(err.find("no such file"), std::string::npos) << err;
  const fs::path good = write("good.toml", "seeds = 1\niterations = 10\n");
  EXPECT_EQ(cli("sweep " + good.string() + " --shard 3/2 --out " + (dir_ / "out").string(), &err),
            2);
  EXPECT_NE(err.find("--shard"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(SweepCliTest, ResumeAfterKillNineLosesAndDuplicatesNothing) {
  const fs::path sweep = write("slow.toml", kSlowSweep);
  ASSERT_EQ(cli("sweep " + sweep.string() + " --jobs 2 --out " + (dir_ / "reference").string()), 0);

  const fs::path out = dir_ / "killed";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::execl(ENDURE_CLI, ENDURE_CLI, "sweep", sweep.c_str(), "--jobs", "1", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Kill once some rows are durable but long before the end.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline &&
         !(fs::exists(out / "runs.csv") && lines(out / "runs.csv") >= 6))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed";
  const std::size_t rows_at_kill = lines(out / "runs.csv") - 1;
  EXPECT_LT(rows_at_kill, 80u);

  std::string err;
  ASSERT_EQ(cli("sweep " + sweep.string() + " --jobs 2 --out " + out.string(), &err), 0) << err;
  const std::string report = read(dir_ / "stdout.txt");
  EXPECT_NE(report.find(std::to_string(rows_at_kill) + " already done"), std::string::npos)
      << report;
  EXPECT_TRUE(read(out / "runs.csv") == read(dir_ / "reference" / "runs.csv"));
  EXPECT_EQ(read(out / "summary.csv"), read(dir_ / "reference" / "summary.csv"));
}

TEST_F(SweepCliTest, ASecondSweepIntoTheSameFolderIsRefusedAndLosesNothing) {
  const fs::path sweep = write(
      "s.toml", "seeds = 16\niterations = 1500\n[grid]\npolicy = [\"greedy\", \"energy-aware\"]\n");
  const fs::path out = dir_ / "shared";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::execl(ENDURE_CLI, ENDURE_CLI, "sweep", sweep.c_str(), "--jobs", "1", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Once the first sweep has written a row it holds the folder.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         !(fs::exists(out / "runs.csv") && lines(out / "runs.csv") >= 2))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::string err;
  const int second = cli("sweep " + sweep.string() + " --jobs 1 --out " + out.string(), &err);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the first sweep failed";
  EXPECT_EQ(second, 2) << err;
  EXPECT_NE(err.find("pid " + std::to_string(pid) + " on host"), std::string::npos) << err;
  // The first sweep's results are whole: every row once, readable, as a resume sees them.
  const endure::RunsCsvFile file = endure::read_runs_csv((out / "runs.csv").string(), false);
  EXPECT_EQ(file.table.rows.size(), 32u);
  ASSERT_EQ(cli("sweep " + sweep.string() + " --jobs 1 --out " + out.string(), &err), 0) << err;
  EXPECT_NE(read(dir_ / "stdout.txt").find("32 already done, 0 run now"), std::string::npos);
}

TEST_F(SweepCliTest, GrowingASweepWithSeedsOrValuesRecomputesNothing) {
  const fs::path two = write(
      "two.toml", "seeds = 2\niterations = 100\n[grid]\npolicy = [\"greedy\", \"energy-aware\"]\n");
  const fs::path three = write(
      "three.toml",
      "seeds = 2\niterations = 100\n[grid]\npolicy = [\"greedy\", \"energy-aware\", \"cbaa\"]\n");
  std::string err;
  ASSERT_EQ(cli("sweep " + two.string() + " --out " + (dir_ / "grown").string(), &err), 0) << err;
  // More seeds: the 4 rows there are kept (re-indexed), only the 4 new runs run.
  ASSERT_EQ(cli("sweep " + two.string() + " --seeds 4 --out " + (dir_ / "grown").string(), &err), 0)
      << err;
  EXPECT_NE(read(dir_ / "stdout.txt").find("4 already done, 4 run now"), std::string::npos)
      << read(dir_ / "stdout.txt");
  ASSERT_EQ(cli("sweep " + two.string() + " --seeds 4 --out " + (dir_ / "fresh").string()), 0);
  EXPECT_EQ(read(dir_ / "grown" / "runs.csv"), read(dir_ / "fresh" / "runs.csv"));
  // More values of a swept key.
  ASSERT_EQ(cli("sweep " + three.string() + " --seeds 4 --out " + (dir_ / "grown").string(), &err),
            0)
      << err;
  EXPECT_NE(read(dir_ / "stdout.txt").find("8 already done, 4 run now"), std::string::npos)
      << read(dir_ / "stdout.txt");
  ASSERT_EQ(cli("sweep " + three.string() + " --seeds 1,2,3,4 --out " + (dir_ / "fresh3").string()),
            0);
  EXPECT_EQ(read(dir_ / "grown" / "runs.csv"), read(dir_ / "fresh3" / "runs.csv"));
}

TEST_F(SweepCliTest, ScenarioReplacesTheFilesAndAResumeOnAnotherScenarioIsRefused) {
  const fs::path sweep = write("s.toml", "seeds = 2\niterations = 50\n");
  const std::string suite = std::string(ENDURE_SOURCE_DIR) + "/scenarios/suite/";
  const fs::path out = dir_ / "suite";
  std::string err;
  ASSERT_EQ(cli("sweep " + sweep.string() + " --scenario " + suite + "corridor.toml --out " +
                    out.string(),
                &err),
            0)
      << err;
  const std::string rows = read(out / "runs.csv");
  EXPECT_EQ(cli("sweep " + sweep.string() + " --scenario " + suite + "wall-gap.toml --out " +
                    out.string(),
                &err),
            2);
  EXPECT_NE(err.find("the scenario changed?"), std::string::npos) << err;
  EXPECT_EQ(read(out / "runs.csv"), rows);
  EXPECT_EQ(cli("sweep " + sweep.string() + " --scenario " + suite + "nowhere.toml --out " +
                    (dir_ / "none").string(),
                &err),
            2);
  EXPECT_FALSE(fs::exists(dir_ / "none"));
}

TEST_F(SweepCliTest, SetAppliesToEveryRunAndABadSetIsNamed) {
  const fs::path sweep = write("s.toml", "seeds = 2\niterations = 50\n");
  std::string err;
  ASSERT_EQ(
      cli("sweep " + sweep.string() + " --set robots.count=3 --out " + (dir_ / "three").string(),
          &err),
      0)
      << err;
  const endure::CsvTable t =
      endure::read_runs_csv((dir_ / "three" / "runs.csv").string(), false).table;
  ASSERT_EQ(t.rows.size(), 2u);
  for (const auto& row : t.rows) {
    EXPECT_EQ(row[t.column("overrides")], "robots.count=3");
    EXPECT_EQ(row[t.column("robots")], "3");
  }
  EXPECT_EQ(
      cli("sweep " + sweep.string() + " --set robots.count=-3 --out " + (dir_ / "bad").string(),
          &err),
      2);
  EXPECT_NE(err.find("--set robots.count=-3"), std::string::npos) << err;
  EXPECT_EQ(err.find("embedded"), std::string::npos) << err;
  EXPECT_EQ(cli("sweep " + sweep.string() + " --set robots.nope=1 --out " + (dir_ / "bad").string(),
                &err),
            2);
  EXPECT_NE(err.find("--set robots.nope=1"), std::string::npos) << err;
  EXPECT_EQ(cli("sweep " + sweep.string() + " --seeds 2,2 --out " + (dir_ / "bad").string(), &err),
            2);
  EXPECT_NE(err.find("--seeds"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  // The same for endure run: the problem is the --set's, not the embedded scenario's.
  EXPECT_EQ(cli("run --set robots.count=-3", &err), 2);
  EXPECT_NE(err.find("--set robots.count=-3"), std::string::npos) << err;
}

TEST_F(SweepCliTest, OutputAtAFileAndSpecialInputsAreClearErrors) {
  const fs::path sweep = write("s.toml", "seeds = 1\niterations = 10\n");
  const fs::path file = write("a_file", "not a folder\n");
  std::string err;
  for (const std::string& args : {"sweep " + sweep.string() + " --out " + file.string(),
                                  "reproduce --seeds 1 --iterations 10 --out " + file.string(),
                                  "collate " + dir_.string() + " --out " + file.string()}) {
    EXPECT_EQ(cli(args, &err), 2) << args;
    EXPECT_NE(err.find("exists and is not a folder"), std::string::npos) << args << ": " << err;
    EXPECT_EQ(err.find("filesystem error"), std::string::npos) << err;
  }
  EXPECT_EQ(read(file), "not a folder\n");
  // A sweep "file" that is a folder or a FIFO (no device nodes in tests).
  EXPECT_EQ(cli("sweep " + dir_.string() + " --out " + (dir_ / "o").string(), &err), 2);
  EXPECT_NE(err.find("is a folder"), std::string::npos) << err;
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(cli("sweep " + fifo.string() + " --out " + (dir_ / "o").string(), &err), 2);
  EXPECT_NE(err.find("not a regular file"), std::string::npos) << err;
  // A runs.csv that is a folder, or a FIFO (which would block a read forever).
  fs::create_directories(dir_ / "shard" / "runs.csv");
  EXPECT_EQ(cli("collate " + (dir_ / "shard").string() + " --out " + (dir_ / "m").string(), &err),
            2);
  EXPECT_NE(err.find("is a folder, not a runs.csv"), std::string::npos) << err;
  fs::create_directories(dir_ / "shard2");
  ASSERT_EQ(::mkfifo((dir_ / "shard2" / "runs.csv").c_str(), 0600), 0);
  EXPECT_EQ(cli("collate " + (dir_ / "shard2").string() + " --out " + (dir_ / "m").string(), &err),
            2);
  EXPECT_NE(err.find("not a regular file"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
  EXPECT_FALSE(fs::exists(dir_ / "m"));
}

TEST_F(SweepCliTest, SweepOutputIsTheSameForOneOrTwoJobs) {
  const fs::path sweep = write(
      "s.toml", "seeds = 4\niterations = 200\n[grid]\npolicy = [\"greedy\", \"energy-aware\"]\n");
  ASSERT_EQ(cli("sweep " + sweep.string() + " --jobs 1 --out " + (dir_ / "j1").string()), 0);
  ASSERT_EQ(cli("sweep " + sweep.string() + " --jobs 2 --out " + (dir_ / "j2").string()), 0);
  EXPECT_EQ(lines(dir_ / "j1" / "runs.csv"), 9u);
  EXPECT_EQ(read(dir_ / "j1" / "runs.csv"), read(dir_ / "j2" / "runs.csv"));
  EXPECT_EQ(read(dir_ / "j1" / "summary.md"), read(dir_ / "j2" / "summary.md"));
}

TEST_F(SweepCliTest, ReproduceWritesTheSameFilesForOneOrTwoJobs) {
  const std::string args = " --seeds 2 --iterations 100,150 --out ";
  ASSERT_EQ(cli("reproduce --jobs 1" + args + (dir_ / "j1").string()), 0);
  ASSERT_EQ(cli("reproduce --jobs 2" + args + (dir_ / "j2").string()), 0);
  EXPECT_EQ(lines(dir_ / "j1" / "runs.csv"), 1u + 5u * 2u * 2u);
  EXPECT_EQ(read(dir_ / "j1" / "runs.csv"), read(dir_ / "j2" / "runs.csv"));
  // The command line written into them names the --out folder; everything else must match.
  for (const char* name : {"summary.json", "tables.md"}) {
    std::string two = read(dir_ / "j2" / name);
    const std::string j2 = (dir_ / "j2").string();
    two.replace(two.find(j2), j2.size(), (dir_ / "j1").string());
    EXPECT_TRUE(read(dir_ / "j1" / name) == two) << name << " differs between --jobs 1 and 2";
  }
  const std::string tables = read(dir_ / "j1" / "tables.md");
  EXPECT_NE(tables.find("n = 2 seeds"), std::string::npos);
  EXPECT_NE(tables.find("reproduce --seeds 2 --iterations 100,150"), std::string::npos);
}

TEST_F(SweepCliTest, ReproduceRejectsBadFlagsWithExitTwo) {
  std::string err;
  EXPECT_EQ(cli("reproduce --seeds 0 --out " + (dir_ / "o").string(), &err), 2);
  EXPECT_EQ(cli("reproduce --set robots.count=-3 --seeds 2 --out " + (dir_ / "o").string(), &err),
            2);
  EXPECT_NE(err.find("robots.count"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(SweepCliTest, CollateMergesShardFolders) {
  const fs::path sweep = write(
      "s.toml", "seeds = 3\niterations = 100\n[grid]\npolicy = [\"greedy\", \"energy-aware\"]\n");
  ASSERT_EQ(cli("sweep " + sweep.string() + " --out " + (dir_ / "all").string()), 0);
  ASSERT_EQ(cli("sweep " + sweep.string() + " --shard 0/2 --out " + (dir_ / "a").string()), 0);
  ASSERT_EQ(cli("sweep " + sweep.string() + " --shard 1/2 --out " + (dir_ / "b").string()), 0);
  ASSERT_EQ(cli("collate " + (dir_ / "a").string() + " " + (dir_ / "b").string() + " --out " +
                (dir_ / "m").string()),
            0);
  EXPECT_EQ(read(dir_ / "m" / "runs.csv"), read(dir_ / "all" / "runs.csv"));
  std::string err;
  EXPECT_EQ(cli("collate " + (dir_ / "a").string() + " " + (dir_ / "a").string() + " --out " +
                    (dir_ / "m2").string(),
                &err),
            2);
  EXPECT_NE(err.find("duplicate"), std::string::npos) << err;
}

TEST_F(SweepCliTest, EveryRowIsReproducibleWithEndureRun) {
  ASSERT_EQ(cli("reproduce --seeds 2 --iterations 120 --out " + (dir_ / "r").string()), 0);
  const std::string text = read(dir_ / "r" / "runs.csv");
  std::vector<std::string> lines_of_file;
  for (std::size_t pos = 0, nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1)
    lines_of_file.push_back(text.substr(pos, nl - pos));
  const auto header = *endure::parse_csv_line(lines_of_file.at(0));
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (std::size_t k : {1u, 4u, 5u}) {  // baseline, no-deadlock-avoidance, deadlock-avoidance
    const auto row = *endure::parse_csv_line(lines_of_file.at(k));
    std::string args =
        "run --json --seed " + row[col("seed")] + " --iterations " + row[col("iterations")];
    std::string overrides = row[col("overrides")];
    for (std::size_t pos = 0; pos <= overrides.size();) {
      const std::size_t end = std::min(overrides.find(';', pos), overrides.size());
      args += " --set '" + overrides.substr(pos, end - pos) + "'";
      pos = end + 1;
    }
    ASSERT_EQ(cli(args), 0) << args;
    const std::string json = read(dir_ / "stdout.txt");
    EXPECT_NE(json.find("\"scenario_hash\": \"" + row[col("scenario_hash")] + "\""),
              std::string::npos)
        << args;
    EXPECT_NE(json.find("\"world_hash\": \"" + row[col("world_hash")] + "\""), std::string::npos)
        << args;
  }
}

}  // namespace
