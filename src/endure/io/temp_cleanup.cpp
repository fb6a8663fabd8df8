// A fixed table of slots, so the signal handler needs no allocation or lock: a slot is claimed
// with a compare-and-swap, filled, then published; the handler only reads published slots.
#include "endure/io/temp_cleanup.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace endure {
namespace {

constexpr int kSlots = 64;
constexpr std::size_t kMaxPathBytes = 4096;

enum SlotState : int { kFree = 0, kFilling = 1, kPublished = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  bool is_directory = false;
  char path[kMaxPathBytes] = {};
};

Slot g_slots[kSlots];
std::atomic<bool> g_installed{false};

extern "C" void remove_temp_paths_and_die(int signal_number) {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == kPublished && !s.is_directory) ::unlink(s.path);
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

TempPathGuard::TempPathGuard(const std::string& path, bool is_directory) {
  if (path.size() >= kMaxPathBytes) return;
  for (int k = 0; k < kSlots; ++k) {
    int expected = kFree;
    if (!g_slots[k].state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_slots[k].path, path.c_str(), path.size() + 1);
    g_slots[k].is_directory = is_directory;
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
