#include "endure/io/atomic_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "endure/core/errors.hpp"
#include "endure/io/temp_cleanup.hpp"
#include "support/temp_dir.hpp"

namespace endure {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public test::TempDirTest {
 protected:
  AtomicFileTest() : TempDirTest("endure_atomic_") {}
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
};

TEST_F(AtomicFileTest, WritesTheExactContents) {
  const fs::path p = dir_ / "out.toml";
  const std::string contents = std::string("line 1\n\0binary\xff", 15) + std::string(100000, 'x');
  write_file_atomically(p.string(), contents);
  EXPECT_EQ(read(p), contents);
  EXPECT_EQ(entries(), 1u);  // no temporary file left behind
}

TEST_F(AtomicFileTest, ReplacesAnExistingFileWhole) {
  const fs::path p = dir_ / "summary.json";
  write_file_atomically(p.string(), std::string(5000, 'a'));
  write_file_atomically(p.string(), "short");
  EXPECT_EQ(read(p), "short");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFileTest, WritesEmptyContents) {
  const fs::path p = dir_ / "empty";
  write_file_atomically(p.string(), "");
  ASSERT_TRUE(fs::exists(p));
  EXPECT_EQ(fs::file_size(p), 0u);
}

TEST_F(AtomicFileTest, MissingDirectoryThrowsNamingThePath) {
  const std::string p = (dir_ / "no_such_dir" / "x.csv").string();
  try {
    write_file_atomically(p, "data");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST_F(AtomicFileTest, FailedRenameLeavesTargetAndNoTemporary) {
  // A non-empty directory cannot be replaced by a file: the rename fails after the write.
  const fs::path target = dir_ / "occupied";
  fs::create_directories(target / "inner");
  EXPECT_THROW(write_file_atomically(target.string(), "data"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(target / "inner"));
  EXPECT_EQ(entries(), 1u);
}

// Reads what is in the pipe now (the reader end is non-blocking): at most `limit` bytes.
std::string drain(int fd, std::size_t limit = 1 << 20) {
  std::string out;
  char buffer[4096];
  while (out.size() < limit) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  return out;
}

bool still_a_fifo(const fs::path& p) {
  return fs::is_fifo(fs::symlink_status(p));
}

TEST_F(AtomicFileTest, WritesThroughAFifoInsteadOfReplacingIt) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A reader first (non-blocking, so this cannot hang), then a write smaller than the pipe.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  write_file_atomically(fifo.string(), "through the pipe\n");
  EXPECT_EQ(drain(reader), "through the pipe\n");
  ::close(reader);
  EXPECT_TRUE(still_a_fifo(fifo));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFileTest, AFifoWhoseReaderLeavesIsABrokenPipeErrorNotASignal) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  // The reader leaves once data arrives; the writer, blocked on a full pipe, gets EPIPE.
  std::thread leaver([reader] {
    pollfd p{reader, POLLIN, 0};
    ::poll(&p, 1, 20000);
    ::close(reader);
  });
  try {
    write_file_atomically(fifo.string(), std::string(1 << 20, 'x'));
    ADD_FAILURE() << "expected a write error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Broken pipe"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fifo.string()), std::string::npos) << e.what();
  }
  leaver.join();
  EXPECT_TRUE(still_a_fifo(fifo));
}

TEST_F(AtomicFileTest, FollowsSymlinksAndReplacesTheFileTheyNameAtomically) {
  fs::create_directories(dir_ / "real");
  const fs::path file = dir_ / "real" / "out.csv";
  std::ofstream(file) << "old";
  ::chmod(file.c_str(), 0640);
  fs::create_symlink("real/out.csv", dir_ / "hop");  // relative to the link's folder
  fs::create_symlink(dir_ / "hop", dir_ / "link");   // absolute, and a chain of two
  write_file_atomically((dir_ / "link").string(), "new");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "hop"));
  EXPECT_EQ(read(file), "new");
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "real"), {}), 1);
}

TEST_F(AtomicFileTest, ADanglingSymlinkCreatesTheFileItNames) {
  fs::create_symlink("target.json", dir_ / "link");
  write_file_atomically((dir_ / "link").string(), "{}");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link"));
  EXPECT_EQ(read(dir_ / "target.json"), "{}");
}

TEST_F(AtomicFileTest, ASymlinkToAFifoWritesThroughTheFifo) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(fifo, dir_ / "link");
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  write_file_atomically((dir_ / "link").string(), "linked");
  EXPECT_EQ(drain(reader), "linked");
  ::close(reader);
  EXPECT_TRUE(still_a_fifo(fifo));
  EXPECT_TRUE(fs::is_symlink(dir_ / "link"));
}

TEST_F(AtomicFileTest, ALinkToAPipeThroughProcWritesIntoThePipe) {
  // /dev/stdout is such a link: /proc/self/fd/1 names "pipe:[N]", which readlink cannot follow.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string proc_fd = "/proc/self/fd/" + std::to_string(fds[1]);
  if (!fs::exists(proc_fd)) GTEST_SKIP() << "no /proc here";
  fs::create_symlink(proc_fd, dir_ / "stdout");
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  write_file_atomically((dir_ / "stdout").string(), "to the pipe");
  EXPECT_EQ(drain(fds[0]), "to the pipe");
  ::close(fds[0]);
  ::close(fds[1]);
  EXPECT_TRUE(fs::is_symlink(dir_ / "stdout"));
}

TEST_F(AtomicFileTest, AFolderOrASymlinkLoopIsRefusedNamingThePath) {
  fs::create_directories(dir_ / "folder");
  EXPECT_THROW(write_file_atomically((dir_ / "folder").string(), "x"), InputError);
  fs::create_symlink("loop_b", dir_ / "loop_a");
  fs::create_symlink("loop_a", dir_ / "loop_b");
  try {
    write_file_atomically((dir_ / "loop_a").string(), "x");
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("loop_a"), std::string::npos) << e.what();
  }
}

// A character device node made in the temporary folder (never a real /dev path): needs root
// (CAP_MKNOD) and a container that allows the device; skipped otherwise.
class DeviceNodeTest : public AtomicFileTest {
 protected:
  fs::path make_node(const char* name, unsigned minor) {
    const fs::path node = dir_ / name;
    if (::geteuid() != 0) return {};
    if (::mknod(node.c_str(), S_IFCHR | 0600, makedev(1, minor)) != 0) return {};
    const int fd = ::open(node.c_str(), O_WRONLY);
    if (fd < 0) return {};
    ::close(fd);
    return node;
  }
};

TEST_F(DeviceNodeTest, AFullDeviceGivesANoSpaceErrorAndStaysADevice) {
  const fs::path full = make_node("full", 7);  // the device numbers of /dev/full
  if (full.empty()) GTEST_SKIP() << "cannot make a character device here (needs root)";
  try {
    write_file_atomically(full.string(), "data");
    ADD_FAILURE() << "expected ENOSPC";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status(full)));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(DeviceNodeTest, ANullDeviceIsWrittenThroughAndStaysADevice) {
  const fs::path null = make_node("null", 3);  // the device numbers of /dev/null
  if (null.empty()) GTEST_SKIP() << "cannot make a character device here (needs root)";
  write_file_atomically(null.string(), "discarded");
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status(null)));
  EXPECT_EQ(entries(), 1u);
}

// Files may not grow past `bytes` while it lives (SIGXFSZ ignored): a write then fails with
// EFBIG, as one on a full disk fails with ENOSPC.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) : previous_signal_(std::signal(SIGXFSZ, SIG_IGN)) {
    ::getrlimit(RLIMIT_FSIZE, &previous_);
    rlimit limit = previous_;
    limit.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previous_signal_);
  }

 private:
  rlimit previous_{};
  void (*previous_signal_)(int);
};

TEST_F(AtomicFileTest, AFolderAppearsWholeOrNotAtAll) {
  const fs::path out = dir_ / "new" / "deeper" / "run";
  {
    const FileSizeLimit limit(4096);
    EXPECT_THROW(write_folder_atomically(
                     out.string(),
                     {{"a.txt", "small"}, {"b.txt", std::string(10000, 'b')}, {"c.txt", "never"}}),
                 std::runtime_error);
  }
  EXPECT_EQ(entries(), 0u);  // no folder, no temporary folder, no created parent
  write_folder_atomically(out.string(), {{"a.txt", "small"}, {"b.txt", "big"}});
  EXPECT_EQ(read(out / "a.txt"), "small");
  EXPECT_EQ(read(out / "b.txt"), "big");
  EXPECT_EQ(std::distance(fs::directory_iterator(out.parent_path()), {}), 1);
}

TEST_F(AtomicFileTest, AnExistingFolderGetsEveryFileOrNone) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out);
  std::ofstream(out / "a.txt") << "old a";
  std::ofstream(out / "notes.md") << "mine";
  {
    const FileSizeLimit limit(4096);
    EXPECT_THROW(write_folder_atomically(out.string(),
                                         {{"a.txt", "new a"}, {"b.txt", std::string(10000, 'b')}}),
                 std::runtime_error);
  }
  EXPECT_EQ(read(out / "a.txt"), "old a");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), {}), 2);  // no b.txt, no temporaries
  write_folder_atomically(out.string(), {{"a.txt", "new a"}, {"b.txt", "b"}});
  EXPECT_EQ(read(out / "a.txt"), "new a");
  EXPECT_EQ(read(out / "b.txt"), "b");
  EXPECT_EQ(read(out / "notes.md"), "mine");
}

TEST_F(AtomicFileTest, AFolderPathThatIsAFileIsRefused) {
  std::ofstream(dir_ / "taken") << "x";
  EXPECT_THROW(write_folder_atomically((dir_ / "taken").string(), {{"a.txt", "a"}}), InputError);
  EXPECT_EQ(read(dir_ / "taken"), "x");
}

TEST_F(AtomicFileTest, ASignalRemovesTheRegisteredTemporaryPaths) {
  const fs::path staging = dir_ / ".staging";
  const fs::path file = staging / "part.csv";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    install_temp_cleanup_handlers();
    ::mkdir(staging.c_str(), 0755);
    const TempPathGuard dir_guard(staging.string(), true);
    std::ofstream(file) << "half";
    const TempPathGuard file_guard(file.string(), false);
    ::raise(SIGTERM);
    ::_exit(0);  // not reached: the handler dies of the signal
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(registered_temp_path_count(), 0);
}

TEST_F(AtomicFileTest, AStagedFolderAppearsOnlyAtCommit) {
  const fs::path out = dir_ / "new" / "results";
  {
    StagedFolder staged(out.string());
    fs::create_directories(fs::path(staged.path()) / "plots" / "10");
    std::ofstream(fs::path(staged.path()) / "plots" / "10" / "a.png") << "png";
    write_file_atomically((fs::path(staged.path()) / "runs.csv").string(), "csv");
    EXPECT_FALSE(fs::exists(out));
    staged.commit();
  }
  EXPECT_EQ(read(out / "runs.csv"), "csv");
  EXPECT_EQ(read(out / "plots" / "10" / "a.png"), "png");
  EXPECT_EQ(std::distance(fs::directory_iterator(out.parent_path()), {}), 1);
  {
    StagedFolder abandoned((dir_ / "other" / "results").string());
    std::ofstream(fs::path(abandoned.path()) / "runs.csv") << "half";
  }
  EXPECT_EQ(entries(), 1u);  // no "other", no staging folder
}

TEST_F(AtomicFileTest, AStagedFolderReplacesItsEntriesInAnExistingFolder) {
  const fs::path out = dir_ / "results";
  fs::create_directories(out / "plots" / "10");
  std::ofstream(out / "plots" / "10" / "old.png") << "old";
  std::ofstream(out / "runs.csv") << "old csv";
  std::ofstream(out / "notes.md") << "mine";
  {
    StagedFolder staged(out.string());
    fs::create_directories(fs::path(staged.path()) / "plots" / "20");
    std::ofstream(fs::path(staged.path()) / "plots" / "20" / "new.png") << "new";
    std::ofstream(fs::path(staged.path()) / "runs.csv") << "new csv";
    staged.commit();
  }
  EXPECT_EQ(read(out / "runs.csv"), "new csv");
  EXPECT_EQ(read(out / "plots" / "20" / "new.png"), "new");
  EXPECT_FALSE(fs::exists(out / "plots" / "10"));
  EXPECT_EQ(read(out / "notes.md"), "mine");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), {}), 3);
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFileTest, AStagedFolderNeverReplacesAPipe) {
  const fs::path out = dir_ / "results";
  fs::create_directories(out);
  ASSERT_EQ(::mkfifo((out / "runs.csv").c_str(), 0600), 0);
  std::ofstream(out / "tables.md") << "old";
  StagedFolder staged(out.string());
  std::ofstream(fs::path(staged.path()) / "tables.md") << "new";
  std::ofstream(fs::path(staged.path()) / "runs.csv") << "new";
  EXPECT_THROW(staged.commit(), std::runtime_error);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(out / "runs.csv")));
  EXPECT_EQ(read(out / "tables.md"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), {}), 2);
}

TEST_F(AtomicFileTest, ASignalRemovesAStagedFolderWithEverythingInIt) {
  const fs::path out = dir_ / "new" / "results";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    install_temp_cleanup_handlers();
    StagedFolder staged(out.string());
    const fs::path deep = fs::path(staged.path()) / "plots" / "10" / "deeper";
    fs::create_directories(deep);
    for (int i = 0; i < 300; ++i)  // more entries than one getdents64 buffer holds
      std::ofstream(deep / ("file-with-a-long-name-" + std::to_string(i) + ".png")) << i;
    std::ofstream(fs::path(staged.path()) / "runs.csv") << "half";
    ::raise(SIGINT);
    ::_exit(0);  // not reached: the handler dies of the signal
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  EXPECT_EQ(entries(), 0u);  // no staging folder, no created parent
}

}  // namespace
}  // namespace endure
