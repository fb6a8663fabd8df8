// The endure binary against an adversarial user (docs/reliability.md): outputs onto its inputs,
// onto pipes, links and devices, a full disk and signals in the write phase, special files as
// input, nonsense values. Every process runs under `timeout`, so a regression that blocks on a
// pipe fails the test instead of hanging it. No test touches a real /dev node: device nodes
// are made in the test's own folder (root only; skipped otherwise).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"

namespace endure {
namespace {

namespace fs = std::filesystem;
using test::CliResult;

// Seconds any one command may take before `timeout` ends it (exit code 124).
constexpr int kCommandTimeoutS = 60;

/// A shell SCRIPT with $ENDURE standing for the binary (under timeout); exit code, stdout and
/// stderr.
CliResult run_shell(const std::string& script, const fs::path& dir) {
  const fs::path err_path = dir / "stderr.txt";
  const std::string command = "ENDURE='timeout " + std::to_string(kCommandTimeoutS) + " " +
                              std::string(ENDURE_CLI) + "'; { " + script + "; } 2>" +
                              err_path.string();
  CliResult r = test::run_shell_command(command, err_path.string());
  fs::remove(err_path);
  return r;
}

class CliReliability : public test::TempDirTest {
 protected:
  CliReliability() : TempDirTest("endure_cli_reliability_") {}

  CliResult endure(const std::string& args) { return run_shell("$ENDURE " + args, dir_); }

  /// A short recording of the paper scenario in the test's folder.
  fs::path record(const std::string& name = "run.bin") {
    const fs::path path = dir_ / name;
    const CliResult r = endure("run --iterations 50 --record " + path.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return path;
  }

  /// Entries of the test's folder whose name contains ".tmp." (staging files or folders).
  std::vector<std::string> temporaries() const {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.path().filename().string().find(".tmp.") != std::string::npos)
        found.push_back(e.path().string());
    return found;
  }

  /// A character device node in the test's folder with the numbers of /dev/<minor> (1, minor),
  /// or an empty path where that is not allowed (not root, or a container that forbids it).
  fs::path device_node(const char* name, unsigned minor) const {
    const fs::path node = dir_ / name;
    if (::geteuid() != 0 || ::mknod(node.c_str(), S_IFCHR | 0600, makedev(1, minor)) != 0)
      return {};
    const int fd = ::open(node.c_str(), O_RDWR);
    if (fd < 0) return {};
    ::close(fd);
    return node;
  }
};

TEST_F(CliReliability, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  const fs::path rec = record();
  const std::string bytes = read(rec);
  fs::create_symlink(rec, dir_ / "link.bin");
  fs::create_hard_link(rec, dir_ / "hard.bin");
  fs::copy_file(rec, dir_ / "page.html");  // view's default output is the name with .html
  fs::create_directories(dir_ / "results");
  std::ofstream(dir_ / "results" / "scenario.toml") << "name = \"mine\"\n";
  const std::string scenario = (dir_ / "results" / "scenario.toml").string();
  fs::create_directories(dir_ / "shard");
  std::ofstream(dir_ / "shard" / "runs.csv") << "index\n";
  struct Case {
    std::string args, needle;
  };
  const std::string r = rec.string();
  const std::string d = dir_.string();
  const Case cases[] = {
      {"view " + r + " -o " + r, "--out: is the input " + r},
      {"view " + r + " -o " + d + "/link.bin", "link.bin: --out: is the input"},
      {"view " + r + " -o " + d + "/hard.bin", "hard.bin: --out: is the input"},
      {"view " + d + "/page.html", "page.html: --out: is the input"},
      {"render " + r + " -o " + r, "--out: is the input"},
      {"render " + r + " -o " + d + "/link.bin", "link.bin: --out: is the input"},
      {"render " + r + " -o " + d + "/a.mp4 --video " + d + "/./a.mp4",
       "--video: is also the output of --out"},
      {"run " + scenario + " --out " + d + "/results", "--out: is the input " + scenario},
      {"run " + scenario + " --record " + scenario, "--record: is the input"},
      {"collate " + d + "/shard --out " + d + "/shard", "--out: is the input"},
      {"sweep " + d + "/shard/runs.csv --out " + d + "/shard", "--out: is the input"},
      {"reproduce " + d + "/shard/runs.csv --out " + d + "/shard --seeds 1 --iterations 1",
       "--out: is the input"},
  };
  for (const Case& c : cases) {
    const CliResult result = endure(c.args);
    EXPECT_EQ(result.exit_code, 2) << c.args << "\n" << result.err;
    EXPECT_NE(result.err.find(c.needle), std::string::npos) << c.args << "\n" << result.err;
    EXPECT_EQ(read(rec), bytes) << c.args;
    EXPECT_EQ(read(scenario), "name = \"mine\"\n") << c.args;
    EXPECT_EQ(read(dir_ / "shard" / "runs.csv"), "index\n") << c.args;
  }
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.bin"));
  EXPECT_FALSE(fs::exists(dir_ / "a.png"));
}

TEST_F(CliReliability, AFifoAsOutputIsWrittenThroughAndStaysAFifo) {
  const fs::path rec = record();
  const fs::path fifo = dir_ / "page.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Our own write end keeps the reader from seeing end-of-file before endure has written;
  // closing it afterwards ends the reader in every case, so nothing can hang.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const int keep_open = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(keep_open, 0);
  ::fcntl(reader, F_SETFL, 0);
  std::string received;
  std::thread drain([&] {
    char buffer[65536];
    for (ssize_t n; (n = ::read(reader, buffer, sizeof buffer)) > 0;)
      received.append(buffer, static_cast<std::size_t>(n));
  });
  const CliResult r = endure("view " + rec.string() + " -o " + fifo.string());
  ::close(keep_open);
  drain.join();
  ::close(reader);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(received.rfind("<!DOCTYPE html>", 0), 0u) << received.substr(0, 100);
  EXPECT_NE(received.find("window.ENDURE_DATA"), std::string::npos);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
}

TEST_F(CliReliability, ASymlinkAsOutputStaysALinkToTheNewFile) {
  const fs::path rec = record();
  fs::create_directories(dir_ / "pages");
  fs::create_symlink("pages/latest.html", dir_ / "latest.html");
  const CliResult r = endure("view " + rec.string() + " -o " + (dir_ / "latest.html").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "latest.html"));
  EXPECT_EQ(read(dir_ / "pages" / "latest.html").rfind("<!DOCTYPE html>", 0), 0u);
}

TEST_F(CliReliability, AFullDeviceGivesANoSpaceErrorAndStaysADevice) {
  const fs::path full = device_node("full.png", 7);  // /dev/full's numbers, in our own folder
  if (full.empty()) GTEST_SKIP() << "cannot make a character device here (needs root)";
  const fs::path rec = record();
  for (const std::string& args : {"view " + rec.string() + " -o " + full.string(),
                                  "run --iterations 5 --record " + full.string()}) {
    const CliResult r = endure(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("cannot write " + full.string() + ": write: No space left on device"),
              std::string::npos)
        << args << "\n"
        << r.err;
    EXPECT_TRUE(fs::is_character_file(fs::symlink_status(full))) << args;
  }
  EXPECT_TRUE(temporaries().empty());
}

TEST_F(CliReliability, RunOutOnAFullDiskLeavesNoFolder) {
  // Files may grow to 1 KiB only (ulimit -f counts 512-byte blocks; SIGXFSZ ignored, so a write
  // past it fails with EFBIG, as one on a full disk fails with ENOSPC).
  const fs::path out = dir_ / "new" / "run";
  const CliResult r = run_shell(
      "trap '' XFSZ; ulimit -f 2; exec $ENDURE run --iterations 20 --out " + out.string(), dir_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "new"));
  EXPECT_TRUE(temporaries().empty());
  const CliResult ok = endure("run --iterations 20 --out " + out.string());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  for (const char* name : {"scenario.toml", "robots.csv", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
}

TEST_F(CliReliability, ASignalInTheWritePhaseRemovesTheTemporaryFiles) {
  // An existing --out folder whose summary.json is a FIFO nobody reads: endure stages
  // scenario.toml and robots.csv beside their targets, then blocks opening the FIFO. There it
  // gets SIGINT, and must remove what it staged.
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  ASSERT_EQ(::mkfifo((out / "summary.json").c_str(), 0600), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl(ENDURE_CLI, ENDURE_CLI, "run", "--iterations", "20", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kCommandTimeoutS);
  int status = 0;
  bool exited = false;
  while (temporaries().size() < 2 && std::chrono::steady_clock::now() < deadline && !exited) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    exited = ::waitpid(child, &status, WNOHANG) == child;
  }
  ASSERT_FALSE(exited) << "endure ended before blocking on the FIFO, with status " << status;
  EXPECT_EQ(temporaries().size(), 2u);
  ::kill(child, SIGINT);
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(out / "scenario.toml"));
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(out / "summary.json")));
}

TEST_F(CliReliability, ReproduceOutOnAFullDiskLeavesNoFolder) {
  const fs::path out = dir_ / "new" / "results";
  const CliResult r = run_shell(
      "trap '' XFSZ; ulimit -f 2; exec $ENDURE reproduce --seeds 1 "
      "--iterations 10 --out " +
          out.string() + " >/dev/null",
      dir_);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "new"));
  EXPECT_TRUE(temporaries().empty());
}

TEST_F(CliReliability, ReproduceOutAppearsWholeOrNotAtAllOnASignal) {
  // SIGINT as soon as anything is staged: either the signal arrived while writing (nothing may
  // be left) or the write had already finished (the folder must then be complete).
  const fs::path out = dir_ / "new" / "results";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int null_fd = ::open("/dev/null", O_WRONLY);
    ::dup2(null_fd, 1);
    ::dup2(null_fd, 2);
    ::execl(ENDURE_CLI, ENDURE_CLI, "reproduce", "--seeds", "1", "--iterations", "10,20",
            "--no-figures", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kCommandTimeoutS);
  int status = 0;
  bool exited = false;
  while (temporaries().empty() && std::chrono::steady_clock::now() < deadline && !exited) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    exited = ::waitpid(child, &status, WNOHANG) == child;
  }
  if (!exited) {
    ::kill(child, SIGINT);
    ASSERT_EQ(::waitpid(child, &status, 0), child);
  }
  EXPECT_EQ(temporaries(), std::vector<std::string>{});
  if (WIFSIGNALED(status)) {
    EXPECT_EQ(WTERMSIG(status), SIGINT);
    EXPECT_FALSE(fs::exists(dir_ / "new"));
  } else {
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    for (const char* name : {"runs.csv", "summary.json", "tables.md", "battery_baseline.csv",
                             "battery_no-connectivity.csv"})
      EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  }
}

TEST_F(CliReliability, SpecialFilesAsInputAreRefusedNamingThem) {
  const fs::path fifo = dir_ / "in.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(dir_ / "shard");
  ASSERT_EQ(::mkfifo((dir_ / "shard" / "runs.csv").c_str(), 0600), 0);
  std::vector<std::pair<std::string, std::string>> cases = {
      {"view " + fifo.string(), fifo.string() + ": is a FIFO (named pipe), not a regular file"},
      {"render " + fifo.string() + " -o " + (dir_ / "f.png").string(),
       fifo.string() + ": is a FIFO"},
      {"collate " + (dir_ / "shard").string() + " --out " + (dir_ / "merged").string(),
       "shard/runs.csv: not a regular file"},
      {"view " + dir_.string(), dir_.string() + ": is a folder"},
  };
  if (const fs::path zero = device_node("zero", 5); !zero.empty()) {
    cases.push_back({"view " + zero.string() + " -o " + (dir_ / "z.html").string(),
                     zero.string() + ": is a character device"});
    cases.push_back({"render " + zero.string() + " -o " + (dir_ / "z.png").string(),
                     zero.string() + ": is a character device"});
  }
  for (const auto& [args, needle] : cases) {
    const CliResult r = endure(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "merged"));
  EXPECT_FALSE(fs::exists(dir_ / "z.html"));
}

TEST_F(CliReliability, NonsenseValuesAreRefusedWithReadableMessages) {
  const fs::path rec = record();
  const std::string trace = (dir_ / "t.json").string();
  std::ofstream(trace) << R"({"profile": "v1", "controller": "si_position", "iterations": 3,
      "initial_poses": [[0, 0, 0]], "goals": [[0.5, 0.5]], "iterations": 4})";
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"run --set dt_s=1e308", "dt_s: magnitude 1e+308 is above the limit"},
      {"run --set arena.x_min_m=-1e308 --set arena.x_max_m=1e308", "arena.x_min_m: magnitude"},
      {"run --record-every 0", "--record-every: '0' must be a whole number at least 1"},
      {"run --iterations 2000000000",
       "--iterations: '2000000000' must be a whole number in 0..1000000000"},
      {"render " + rec.string() + " -o " + (dir_ / "x.png").string() + " --trail nan",
       "--trail: 'nan' is not a finite number"},
      {"render " + rec.string() + " -o " + (dir_ / "x.png").string() + " --trail 1e999",
       "--trail: '1e999' is not a finite number"},
      {"bench --policy nope --robots 2", "--policy: unknown policy \"nope\""},
      {"reproduce --iterations 10,10 --seeds 1", "--iterations: run length 10 is given twice"},
      {"trace " + trace, "t.json: iterations: the key appears more than once"},
      {"run --set 'obstacles.polygons=[{vertices_m=[[0.1,0.1],[0.5,0.1],[0.1,0.4],[0.5,0.5]]}]'",
       "obstacles.polygons[0].vertices_m: the polygon is not simple"},
  };
  for (const Case& c : cases) {
    const CliResult r = endure(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("1797693"), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_LT(r.err.size(), 2000u) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  }
}

}  // namespace
}  // namespace endure
