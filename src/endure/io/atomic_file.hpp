// Crash-safe file output: readers see either the old file or the complete new one, never a
// half-written file (results, summaries, recordings, pages and canonical scenarios are written
// this way). Only regular files are ever replaced:
// - a missing path or a regular file: a temporary file beside it, renamed over it when complete;
// - a symbolic link: followed (every hop) and the file it resolves to is written as above, so
//   the link stays a link;
// - a character device or a FIFO (/dev/null, /dev/stdout, a named pipe): written through in
//   place, never replaced; write errors (ENOSPC from /dev/full, EPIPE) are reported;
// - a directory, block device or socket: refused with an InputError (exit code 2).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace endure {

/// Writes `contents` to `path` as described above. Throws std::runtime_error naming `path` on
/// a write failure, and then leaves no temporary file behind and any previous file untouched.
void write_file_atomically(const std::string& path, std::string_view contents);

/// The same, for output produced piece by piece: write() appends, commit() makes it visible.
/// Destroyed without commit(), it removes its temporary file (the target stays as it was).
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(std::string_view data);
  void commit();

  struct State;

 private:
  std::unique_ptr<State> state_;
};

/// One file of a folder written by write_folder_atomically().
struct FolderFile {
  std::string name;  ///< a plain file name, no '/'
  std::string contents;
};

/// Writes `files` into the folder `dir` so that it appears whole or not at all. A missing or
/// empty `dir` is built as a sibling temporary folder and renamed into place; the missing
/// parent folders are created first and removed again on failure. Into an existing non-empty
/// folder, every file is first written beside its target and the renames follow only once
/// all are complete (other files there are left alone). A `dir` that is not a folder is an
/// InputError. Temporary paths are removed on failure and on SIGINT/SIGTERM/SIGHUP
/// (io/temp_cleanup.hpp).
void write_folder_atomically(const std::string& dir, const std::vector<FolderFile>& files);

/// A folder of any shape (subfolders, files written by other code) built in a staging folder
/// and moved into `dir` by commit(), so it appears whole or not at all. A missing `dir` is
/// staged as a sibling `.NAME.tmp.XXXXXX` (missing parents are created, and removed again on
/// failure) and renamed into place; an existing folder gets a `.stage.tmp.XXXXXX` inside it
/// whose entries replace their namesakes only once every one is complete (an entry whose
/// namesake is neither a regular file nor a folder fails commit() before any rename). Without
/// commit(), and on SIGINT/SIGTERM/SIGHUP, the staging folder is removed with its contents.
class StagedFolder {
 public:
  explicit StagedFolder(const std::string& dir);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// The staging folder: write everything here.
  const std::string& path() const;
  /// fsyncs the staged files and moves them into place. Throws naming `dir` on failure.
  void commit();

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace endure
