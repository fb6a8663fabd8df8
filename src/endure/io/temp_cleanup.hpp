// Temporary files and folders this process is writing (atomic writers' staging files), removed
// by a SIGINT/SIGTERM/SIGHUP handler so an interrupted write leaves nothing behind.
#pragma once

#include <string>

namespace endure {

/// Installs the handlers (once; later calls do nothing). On one of these signals the handler
/// removes every registered path (files first, then folders, deepest first) and then dies of
/// the signal with its default action, so the exit status still says which signal it was.
void install_temp_cleanup_handlers();

/// Registers `path` for removal on a signal while the guard lives. Holds at most 64 paths of
/// at most 4095 bytes at a time; beyond that a path is simply not registered (best effort).
/// A folder registered with `whole_tree` is removed with everything in it (at most 16 levels
/// deep), for staging folders whose files are not registered one by one.
class TempPathGuard {
 public:
  TempPathGuard(const std::string& path, bool is_directory, bool whole_tree = false);
  ~TempPathGuard();
  TempPathGuard(const TempPathGuard&) = delete;
  TempPathGuard& operator=(const TempPathGuard&) = delete;

 private:
  int slot_ = -1;
};

/// How many paths are registered now (for tests).
int registered_temp_path_count();

}  // namespace endure
