// A fixed table of slots, so the signal handler needs no allocation or lock: a slot is claimed
// with a compare-and-swap, filled, then published; the handler only reads published slots.
#include "endure/io/temp_cleanup.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace endure {
namespace {

constexpr int kSlots = 64;
constexpr std::size_t kMaxPathBytes = 4096;

enum SlotState : int { kFree = 0, kFilling = 1, kPublished = 2 };

// Deepest nesting remove_tree_at() descends into.
constexpr int kMaxTreeDepth = 16;

struct Slot {
  std::atomic<int> state{kFree};
  bool is_directory = false;
  bool whole_tree = false;
  char path[kMaxPathBytes] = {};
};

Slot g_slots[kSlots];
std::atomic<bool> g_installed{false};

// Removes everything inside the open folder `dir_fd`, with async-signal-safe system calls only
// (getdents64, openat, unlinkat). Entries are removed while listing, so each buffer is read
// again from the start until a pass removes nothing.
void remove_tree_at(int dir_fd, int depth) {
  alignas(8) char buffer[4096];
  for (bool removed = true; removed;) {
    removed = false;
    ::lseek(dir_fd, 0, SEEK_SET);
    for (;;) {
      const long n = ::syscall(SYS_getdents64, dir_fd, buffer, sizeof buffer);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        const auto* entry = reinterpret_cast<const struct dirent64*>(buffer + off);
        off += entry->d_reclen;
        const char* name = entry->d_name;
        if (name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0'))) continue;
        if (::unlinkat(dir_fd, name, 0) == 0) {
          removed = true;
          continue;
        }
        if (depth >= kMaxTreeDepth) continue;
        const int sub = ::openat(dir_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (sub < 0) continue;
        remove_tree_at(sub, depth + 1);
        ::close(sub);
        if (::unlinkat(dir_fd, name, AT_REMOVEDIR) == 0) removed = true;
      }
    }
  }
}

extern "C" void remove_temp_paths_and_die(int signal_number) {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == kPublished && !s.is_directory) ::unlink(s.path);
  for (Slot& s : g_slots) {
    if (s.state.load(std::memory_order_acquire) != kPublished || !s.whole_tree) continue;
    const int fd = ::open(s.path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) continue;
    remove_tree_at(fd, 0);
    ::close(fd);
  }
  // Folders: repeat until no rmdir succeeds, so nested staging folders go deepest first.
  for (bool removed = true; removed;) {
    removed = false;
    for (Slot& s : g_slots)
      if (s.state.load(std::memory_order_acquire) == kPublished && s.is_directory &&
          ::rmdir(s.path) == 0) {
        s.state.store(kFree, std::memory_order_release);
        removed = true;
      }
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

}  // namespace

void install_temp_cleanup_handlers() {
  if (g_installed.exchange(true)) return;
  struct sigaction action = {};
  action.sa_handler = remove_temp_paths_and_die;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, sig);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction previous = {};
    // A signal the caller chose to ignore (nohup, a shell's background job) stays ignored.
    if (::sigaction(sig, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
    ::sigaction(sig, &action, nullptr);
  }
}

TempPathGuard::TempPathGuard(const std::string& path, bool is_directory, bool whole_tree) {
  if (path.size() >= kMaxPathBytes) return;
  for (int k = 0; k < kSlots; ++k) {
    int expected = kFree;
    if (!g_slots[k].state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_slots[k].path, path.c_str(), path.size() + 1);
    g_slots[k].is_directory = is_directory || whole_tree;
    g_slots[k].whole_tree = whole_tree;
    g_slots[k].state.store(kPublished, std::memory_order_release);
    slot_ = k;
    return;
  }
}

TempPathGuard::~TempPathGuard() {
  if (slot_ >= 0) g_slots[slot_].state.store(kFree, std::memory_order_release);
}

int registered_temp_path_count() {
  int n = 0;
  for (const Slot& s : g_slots) n += s.state.load() == kPublished ? 1 : 0;
  return n;
}

}  // namespace endure
