// StagedFolder (atomic_file.hpp): a folder of any shape built in a staging folder and moved into
// place by commit().
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/io/atomic_file.hpp"
#include "endure/io/atomic_file_internal.hpp"
#include "endure/io/temp_cleanup.hpp"

namespace endure {

using namespace atomic_detail;
namespace fs = std::filesystem;

namespace {

/// fsyncs every file and folder under `root` (best effort for folders, as sync_directory()).
void sync_tree(const std::string& requested, const fs::path& root) {
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root)) {
    if (e.is_directory()) {
      sync_directory(e.path().string());
      continue;
    }
    const int fd = ::open(e.path().c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(requested, "cannot open " + e.path().string(), errno);
    const int err = ::fsync(fd) == 0 ? 0 : errno;
    ::close(fd);
    if (err != 0) fail(requested, "fsync " + e.path().string(), err);
  }
  sync_directory(root.string());
}

}  // namespace

struct StagedFolder::State {
  std::string requested;
  std::string dir;  ///< after following symbolic links
  std::string tmp;
  bool merge = false;                ///< dir existed: entries are moved into it one by one
  std::vector<std::string> created;  ///< missing parents created, outermost first
  std::vector<std::unique_ptr<TempPathGuard>> guards;
  bool done = false;

  void remove_staging() {
    std::error_code ec;
    if (!tmp.empty()) fs::remove_all(tmp, ec);
    for (auto it = created.rbegin(); it != created.rend(); ++it) ::rmdir(it->c_str());
    guards.clear();
    done = true;
  }
};

StagedFolder::StagedFolder(const std::string& dir) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.requested = dir;
  const Target target = resolve_target(dir, dir);
  if (target.kind != TargetKind::kMissing && target.kind != TargetKind::kDirectory)
    throw InputError(dir, "", "exists and is not a folder; give a folder name");
  s.dir = target.path;
  s.merge = target.kind == TargetKind::kDirectory;
  // From the first folder created to the staging folder's registration, no cleanup signal.
  const CleanupSignalsHeld held;
  std::string pattern;
  if (s.merge) {
    pattern = (fs::path(s.dir) / ".stage.tmp.XXXXXX").string();
  } else {
    s.created = create_missing_parents(s.dir);
    for (const std::string& p : s.created)
      s.guards.push_back(std::make_unique<TempPathGuard>(p, true));
    pattern =
        (fs::path(parent_of(s.dir)) / ("." + fs::path(s.dir).filename().string() + ".tmp.XXXXXX"))
            .string();
  }
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (::mkdtemp(name.data()) == nullptr) {
    const int err = errno;
    s.remove_staging();
    fail(dir, "cannot create a temporary folder for it", err);
  }
  s.tmp = name.data();
  s.guards.push_back(std::make_unique<TempPathGuard>(s.tmp, true, true));
  ::chmod(s.tmp.c_str(), 0755);
}

StagedFolder::~StagedFolder() {
  if (!state_->done) state_->remove_staging();
}

const std::string& StagedFolder::path() const {
  return state_->tmp;
}

void StagedFolder::commit() {
  State& s = *state_;
  try {
    sync_tree(s.requested, s.tmp);
    if (!s.merge) {
      if (::rename(s.tmp.c_str(), s.dir.c_str()) != 0)
        fail(s.requested, "rename the folder into place", errno);
      s.tmp.clear();
      s.guards.clear();
      sync_directory(parent_of(s.dir));
      s.done = true;
      return;
    }
    // Every namesake must be a file or folder that may be replaced, before the first rename.
    std::vector<fs::path> entries;
    for (const fs::directory_entry& e : fs::directory_iterator(s.tmp)) {
      const fs::path target = fs::path(s.dir) / e.path().filename();
      struct stat st = {};
      if (::lstat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
        fail(s.requested, target.string() + " is not a regular file or folder; not replaced",
             EEXIST);
      entries.push_back(e.path());
    }
    for (const fs::path& from : entries) {
      const fs::path to = fs::path(s.dir) / from.filename();
      if (fs::is_directory(fs::symlink_status(to))) {
        // A folder cannot be renamed over a non-empty one: move the old one aside first.
        const fs::path old =
            fs::path(s.tmp).parent_path() /
            ("." + from.filename().string() + ".old" + fs::path(s.tmp).extension().string());
        if (::rename(to.c_str(), old.c_str()) != 0)
          fail(s.requested, "move aside " + to.string(), errno);
        if (::rename(from.c_str(), to.c_str()) != 0)
          fail(s.requested, "rename " + to.string(), errno);
        std::error_code ec;
        fs::remove_all(old, ec);
      } else if (::rename(from.c_str(), to.c_str()) != 0) {
        fail(s.requested, "rename " + to.string(), errno);
      }
    }
    ::rmdir(s.tmp.c_str());
    s.tmp.clear();
    s.guards.clear();
    sync_directory(s.dir);
    s.done = true;
  } catch (...) {
    s.remove_staging();
    throw;
  }
}

}  // namespace endure
