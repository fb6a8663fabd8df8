// open(O_NONBLOCK) returns at once even on a FIFO without a writer; fstat on the open file then
// decides, so the file checked is the file read (no window between a stat and the open).
#include "endure/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "endure/core/errors.hpp"

namespace endure {
namespace {

std::string kind_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void refuse(const std::string& path, const std::string& what, mode_t mode) {
  throw InputError(
      path, "",
      "is " + kind_name(mode) + ", not a regular file; give the " + what + " file itself");
}

}  // namespace

InputFile::InputFile(const std::string& path, const std::string& what) : path_(path), what_(what) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd_ < 0) {
    const int err = errno;
    throw InputError(
        path, "",
        err == ENOENT ? "no such file" : "cannot open the " + what + ": " + std::strerror(err));
  }
  struct stat st = {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    const mode_t mode = st.st_mode;
    ::close(fd_);
    fd_ = -1;
    refuse(path, what, mode);
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::string InputFile::read_up_to(std::size_t n) {
  std::string out(n, '\0');
  std::size_t got = 0;
  while (got < n) {
    const ssize_t k = ::read(fd_, out.data() + got, n - got);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0)
      throw InputError(path_, "", "cannot read the " + what_ + ": " + std::strerror(errno));
    if (k == 0) break;
    got += static_cast<std::size_t>(k);
  }
  out.resize(got);
  return out;
}

std::string InputFile::read_exact(std::size_t n) {
  std::string out = read_up_to(n);
  if (out.size() != n)
    throw InputError(path_, "",
                     "truncated " + what_ + ": expected " + std::to_string(n) +
                         " more bytes, found " + std::to_string(out.size()));
  return out;
}

void refuse_special_file(const std::string& path, const std::string& what) {
  struct stat st = {};
  if (::stat(path.c_str(), &st) != 0) return;
  if (!S_ISREG(st.st_mode)) refuse(path, what, st.st_mode);
}

}  // namespace endure
