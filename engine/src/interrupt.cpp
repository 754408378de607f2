#include "hexflow/engine/interrupt.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>

namespace hexflow {

namespace {
constexpr std::size_t kPathMax = 4096;

// A slot is claimed (state 1) while its path is written, then published (state 2): the
// handler reads only published slots, so it never sees a half-written path.
struct Slot {
  std::atomic<int> state{0};
  char path[kPathMax];
};
std::array<Slot, kMaxInterruptFiles> g_slots;
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

void write_all(const char* s) {
  std::size_t n = std::strlen(s);
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}

extern "C" void on_interrupt(int sig) {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
  write_all(sig == SIGINT ? "hexflow: interrupted (SIGINT): stopped, no output written or changed\n"
                          : "hexflow: terminated (SIGTERM): stopped, no output written or changed\n");
  ::_exit(128 + sig);
}
}  // namespace

InterruptCleanup::InterruptCleanup(const std::filesystem::path& path) {
  const std::string abs = std::filesystem::absolute(path).string();  // the handler runs in any cwd
  if (abs.size() >= kPathMax) return;
  for (int i = 0; i < kMaxInterruptFiles; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) continue;
    std::memcpy(g_slots[i].path, abs.c_str(), abs.size() + 1);
    g_slots[i].state.store(2, std::memory_order_release);
    slot_ = i;
    return;
  }
}

InterruptCleanup::~InterruptCleanup() {
  if (slot_ >= 0) g_slots[slot_].state.store(0, std::memory_order_release);
}

InterruptCleanup& InterruptCleanup::operator=(InterruptCleanup&& other) noexcept {
  if (this != &other) {
    if (slot_ >= 0) g_slots[slot_].state.store(0, std::memory_order_release);
    slot_ = other.slot_;
    other.slot_ = -1;
  }
  return *this;
}

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int registered_interrupt_files() {
  int n = 0;
  for (const Slot& s : g_slots) n += s.state.load(std::memory_order_acquire) == 2;
  return n;
}

}  // namespace hexflow
