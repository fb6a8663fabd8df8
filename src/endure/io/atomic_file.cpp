// Atomic output: mkstemp in the target's directory (rename is atomic only within one file
// system), write, fsync, rename, then fsync the directory so the rename itself is durable.
// The target is inspected first and again just before the rename, so a device, pipe or link
// is never renamed over.
#include "endure/io/atomic_file.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/io/atomic_file_internal.hpp"
#include "endure/io/temp_cleanup.hpp"

namespace endure {
namespace atomic_detail {
namespace {

namespace fs = std::filesystem;

TargetKind kind_of(mode_t mode) {
  if (S_ISREG(mode)) return TargetKind::kRegular;
  if (S_ISCHR(mode) || S_ISFIFO(mode)) return TargetKind::kStream;
  if (S_ISDIR(mode)) return TargetKind::kDirectory;
  return TargetKind::kUnwritable;  // block device, socket
}

}  // namespace

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error("cannot write " + path + ": " + what + ": " + std::strerror(err));
}

Target resolve_target(const std::string& path, const std::string& requested) {
  // What the path finally names, as the kernel follows it: a device, pipe or folder is used
  // through the path as given, which also covers /proc's magic links (/dev/stdout ->
  // /proc/self/fd/1 -> "pipe:[N]", which names nothing readlink could follow).
  struct stat followed = {};
  if (::stat(path.c_str(), &followed) == 0 && !S_ISREG(followed.st_mode))
    return {path, kind_of(followed.st_mode), followed.st_mode};
  std::string current = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st = {};
    if (::lstat(current.c_str(), &st) != 0) {
      if (errno == ENOENT) return {current, TargetKind::kMissing, 0};
      fail(requested, "cannot inspect " + current, errno);
    }
    if (!S_ISLNK(st.st_mode)) return {current, kind_of(st.st_mode), st.st_mode};
    std::error_code ec;
    const fs::path link = fs::read_symlink(current, ec);
    if (ec) fail(requested, "cannot read the link " + current, ec.value());
    current =
        link.is_absolute() ? link.string() : (fs::path(current).parent_path() / link).string();
  }
  fail(requested, "following its links", ELOOP);
}

std::string parent_of(const std::string& path) {
  const fs::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

int write_all(int fd, std::string_view data) {
  sigset_t pipe_only;
  sigset_t previous;
  sigemptyset(&pipe_only);
  sigaddset(&pipe_only, SIGPIPE);
  ::pthread_sigmask(SIG_BLOCK, &pipe_only, &previous);
  int err = 0;
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  if (err == EPIPE) {
    // Consume the SIGPIPE our write raised, so it does not arrive once unblocked.
    const timespec no_wait = {0, 0};
    ::sigtimedwait(&pipe_only, nullptr, &no_wait);
  }
  ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  return err;
}

void sync_directory(const std::string& dir) {
  // Best effort: some file systems refuse fsync on directories; the data is already renamed.
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

std::vector<std::string> create_missing_parents(const std::string& dir) {
  std::vector<std::string> missing;
  for (std::filesystem::path p = std::filesystem::path(dir).parent_path();
       !p.empty() && !std::filesystem::exists(p); p = p.parent_path()) {
    missing.insert(missing.begin(), p.string());
    if (p == p.parent_path()) break;
  }
  for (const std::string& p : missing)
    if (::mkdir(p.c_str(), 0755) != 0 && errno != EEXIST) {
      const int err = errno;
      for (auto it = missing.rbegin(); it != missing.rend(); ++it) ::rmdir(it->c_str());
      fail(dir, "cannot create the folder " + p, err);
    }
  return missing;
}

}  // namespace atomic_detail

namespace {

using namespace atomic_detail;
namespace fs = std::filesystem;

void refuse_unwritable(const Target& t, const std::string& requested) {
  const std::string what = S_ISBLK(t.mode)    ? "a block device"
                           : S_ISSOCK(t.mode) ? "a socket"
                                              : "not a regular file";
  const std::string where = t.path == requested ? "" : " (it links to " + t.path + ")";
  if (t.kind == TargetKind::kDirectory)
    throw InputError(requested, "", "is a folder" + where + "; give a file name");
  throw InputError(
      requested, "",
      "is " + what + where + "; endure writes regular files, character devices and pipes only");
}

}  // namespace

/// One output in progress: a temporary file beside a regular (or missing) target, or the
/// target itself when it is a device or a pipe.
struct AtomicFileWriter::State {
  std::string requested;  ///< the path as given, for messages
  Target target;
  std::string tmp;  ///< empty when writing through
  std::optional<TempPathGuard> guard;
  int fd = -1;
  int error = 0;
  const char* step = "write";
  bool done = false;

  ~State() {
    if (!done) abandon();
  }

  void open() {
    target = resolve_target(requested, requested);
    if (target.kind == TargetKind::kDirectory || target.kind == TargetKind::kUnwritable)
      refuse_unwritable(target, requested);
    if (target.kind == TargetKind::kStream) {
      // No O_CREAT, no O_TRUNC: a device or pipe is used as it is. A FIFO blocks here until
      // it has a reader, as a shell redirection does.
      fd = ::open(target.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
      if (fd < 0) fail(requested, "cannot open " + target.path, errno);
      struct stat st = {};
      if (::fstat(fd, &st) != 0 || kind_of(st.st_mode) != TargetKind::kStream) {
        ::close(fd);
        fd = -1;
        fail(requested, target.path + " changed while it was opened", EAGAIN);
      }
      return;
    }
    const std::string dir = parent_of(target.path);
    const std::string pattern =
        (fs::path(dir) / ("." + fs::path(target.path).filename().string() + ".tmp.XXXXXX"))
            .string();
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const CleanupSignalsHeld held;
    fd = ::mkstemp(name.data());
    if (fd < 0) fail(requested, "cannot create a temporary file in " + dir, errno);
    tmp = name.data();
    guard.emplace(tmp, false);
    // mkstemp creates 0600; results are meant to be shared, and a replaced file keeps its
    // mode. (umask is process-wide and racy under threads, so it is not consulted.)
    ::fchmod(fd, target.kind == TargetKind::kRegular ? (target.mode & 07777) : 0644);
  }

  void write(std::string_view data) {
    if (error == 0) error = write_all(fd, data);
  }

  /// Everything short of the rename: fsync and close. Throws (and cleans up) on any error.
  void finish() {
    if (error == 0 && !tmp.empty() && ::fsync(fd) != 0) {
      error = errno;
      step = "fsync";
    }
    if (::close(fd) != 0 && error == 0) {
      error = errno;
      step = "close";
    }
    fd = -1;
    if (error != 0) abandon_and_throw();
  }

  /// The rename; the target must still be regular or missing (re-checked just before).
  void publish() {
    if (!tmp.empty()) {
      struct stat st = {};
      const bool missing = ::lstat(target.path.c_str(), &st) != 0 && errno == ENOENT;
      if (!missing && !S_ISREG(st.st_mode)) {
        error = EEXIST;
        step = "the target stopped being a regular file while it was written";
        abandon_and_throw();
      }
      if (::rename(tmp.c_str(), target.path.c_str()) != 0) {
        error = errno;
        step = "rename";
        abandon_and_throw();
      }
      guard.reset();
      sync_directory(parent_of(target.path));
    }
    done = true;
  }

  [[noreturn]] void abandon_and_throw() {
    abandon();
    fail(requested, step, error);
  }

  void abandon() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!tmp.empty()) ::unlink(tmp.c_str());
    guard.reset();
    done = true;
  }
};

AtomicFileWriter::AtomicFileWriter(const std::string& path) : state_(std::make_unique<State>()) {
  state_->requested = path;
  state_->open();
}

AtomicFileWriter::~AtomicFileWriter() = default;

void AtomicFileWriter::write(std::string_view data) {
  state_->write(data);
}

void AtomicFileWriter::commit() {
  state_->finish();
  state_->publish();
}

void write_file_atomically(const std::string& path, std::string_view contents) {
  AtomicFileWriter out(path);
  out.write(contents);
  out.commit();
}

namespace {

/// A missing `dir`: build it as a sibling temporary folder, then rename it into place.
void write_new_folder(const std::string& requested, const std::string& dir,
                      const std::vector<FolderFile>& files) {
  const std::vector<std::string> created = create_missing_parents(dir);
  const auto remove_created = [&] {
    for (auto it = created.rbegin(); it != created.rend(); ++it) ::rmdir(it->c_str());
  };
  const std::string parent = parent_of(dir);
  const std::string pattern =
      (fs::path(parent) / ("." + fs::path(dir).filename().string() + ".tmp.XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  std::optional<CleanupSignalsHeld> held(std::in_place);
  if (::mkdtemp(name.data()) == nullptr) {
    const int err = errno;
    remove_created();
    fail(requested, "cannot create a temporary folder in " + parent, err);
  }
  const std::string tmp_dir = name.data();
  TempPathGuard dir_guard(tmp_dir, true);
  held.reset();
  ::chmod(tmp_dir.c_str(), 0755);
  std::vector<std::string> written;
  std::vector<std::unique_ptr<TempPathGuard>> guards;
  const auto abandon = [&](const std::string& what, int err) {
    for (const std::string& f : written) ::unlink(f.c_str());
    ::rmdir(tmp_dir.c_str());
    remove_created();
    fail(requested, what, err);
  };
  for (const FolderFile& file : files) {
    const std::string path = (fs::path(tmp_dir) / file.name).string();
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) abandon("cannot create " + path, errno);
    written.push_back(path);
    guards.push_back(std::make_unique<TempPathGuard>(path, false));
    int err = write_all(fd, file.contents);
    if (err == 0 && ::fsync(fd) != 0) err = errno;
    if (::close(fd) != 0 && err == 0) err = errno;
    if (err != 0) abandon("write " + file.name, err);
  }
  sync_directory(tmp_dir);
  if (::rename(tmp_dir.c_str(), dir.c_str()) != 0) abandon("rename the folder into place", errno);
  sync_directory(parent);
}

}  // namespace

void write_folder_atomically(const std::string& dir, const std::vector<FolderFile>& files) {
  for (const FolderFile& f : files)
    if (f.name.empty() || f.name.find('/') != std::string::npos || f.name == "." || f.name == "..")
      throw std::invalid_argument("write_folder_atomically: bad file name '" + f.name + "'");
  const Target target = resolve_target(dir, dir);
  if (target.kind == TargetKind::kMissing) {
    write_new_folder(dir, target.path, files);
    return;
  }
  if (target.kind != TargetKind::kDirectory)
    throw InputError(dir, "", "exists and is not a folder; give a folder name");
  // An existing folder: every file complete beside its target before the first rename.
  std::vector<std::unique_ptr<AtomicFileWriter::State>> staged;
  for (const FolderFile& f : files) {
    auto s = std::make_unique<AtomicFileWriter::State>();
    s->requested = (fs::path(target.path) / f.name).string();
    s->open();
    staged.push_back(std::move(s));
    staged.back()->write(f.contents);
  }
  try {
    for (auto& s : staged) s->finish();
  } catch (...) {
    for (auto& s : staged)
      if (!s->done) s->abandon();
    throw;
  }
  for (auto& s : staged) s->publish();
}

}  // namespace endure
