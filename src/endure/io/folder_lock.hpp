// An exclusive lock on an output folder, so two processes never write one sweep folder at once:
// flock(2) on FOLDER/.endure.lock, which the kernel releases when the holder exits (even after
// kill -9), so a stale lock file is harmless. The holder writes "pid host" into the file, so the
// process that is refused can name it.
#pragma once

#include <string>

namespace endure {

/// Throws InputError (key `--out`) if `folder` exists and is not a folder, so an output folder
/// given at a file fails with a clear message before any work.
void require_output_folder(const std::string& folder);

class FolderLock {
 public:
  /// Locks `folder` (which must exist) or throws InputError naming the folder and the holder's
  /// pid and host when another process holds it; std::runtime_error on any other failure.
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// The lock file's name inside the folder.
  static constexpr const char* kFileName = ".endure.lock";

 private:
  int fd_ = -1;
};

}  // namespace endure
