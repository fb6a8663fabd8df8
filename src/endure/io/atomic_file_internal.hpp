// Shared by the atomic file and folder writers (atomic_file.cpp) and the staged folders
// (staged_folder.cpp); not part of the library's interface.
#pragma once

#include <pthread.h>
#include <signal.h>
#include <sys/types.h>

#include <string>
#include <string_view>
#include <vector>

namespace endure::atomic_detail {

/// Throws std::runtime_error "cannot write PATH: WHAT: strerror(err)".
[[noreturn]] void fail(const std::string& path, const std::string& what, int err);

enum class TargetKind { kMissing, kRegular, kStream, kDirectory, kUnwritable };

struct Target {
  std::string path;  ///< after following every symbolic link
  TargetKind kind = TargetKind::kMissing;
  mode_t mode = 0;
};

/// Follows `path` through symbolic links (relative ones from the link's folder) to what it
/// names; `requested` is the path the user gave, for messages.
Target resolve_target(const std::string& path, const std::string& requested);

/// The folder `path` is in ("." for a bare name).
std::string parent_of(const std::string& path);

/// Writes all of `data`, retrying short writes and EINTR; returns 0 or the errno. SIGPIPE is
/// blocked meanwhile, so a pipe whose reader went away gives EPIPE instead of killing us.
int write_all(int fd, std::string_view data);

/// Holds SIGINT, SIGTERM and SIGHUP back while a temporary path is created and registered for
/// cleanup, so a signal cannot arrive between the two and leave the path behind.
class CleanupSignalsHeld {
 public:
  CleanupSignalsHeld() {
    sigset_t held;
    sigemptyset(&held);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&held, sig);
    ::pthread_sigmask(SIG_BLOCK, &held, &previous_);
  }
  ~CleanupSignalsHeld() { ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  CleanupSignalsHeld(const CleanupSignalsHeld&) = delete;
  CleanupSignalsHeld& operator=(const CleanupSignalsHeld&) = delete;

 private:
  sigset_t previous_;
};

/// fsyncs the folder, so that renames into it are durable (best effort).
void sync_directory(const std::string& dir);

/// Creates the missing folders of `dir` (not `dir` itself) and returns them, outermost first.
std::vector<std::string> create_missing_parents(const std::string& dir);

}  // namespace endure::atomic_detail
