// Opening an input file the user named: only regular files are read. A device (/dev/zero), a
// FIFO or a folder is refused before a byte is read, naming the file, so a reader can neither
// block forever on a pipe nor read gigabytes of zeros before finding the content wrong.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace endure {

/// A regular file open for reading. Every failure is an InputError naming the file.
class InputFile {
 public:
  /// `what` names the kind of file in messages, e.g. "recording".
  InputFile(const std::string& path, const std::string& what);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::string& path() const { return path_; }
  /// The size when opened (bytes).
  std::uint64_t size() const { return size_; }
  /// Up to `n` bytes (fewer only at the end of the file).
  std::string read_up_to(std::size_t n);
  /// Exactly `n` bytes, or an InputError saying the file is truncated.
  std::string read_exact(std::size_t n);

 private:
  std::string path_;
  std::string what_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// Throws the InputError InputFile would if `path` exists and is not a regular file (after
/// links); a missing path passes. Never opens the path, so a FIFO cannot block.
void refuse_special_file(const std::string& path, const std::string& what);

}  // namespace endure
