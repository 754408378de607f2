#include "hexflow/engine/progress.h"

#include <atomic>

namespace hexflow {

namespace {
std::function<void()> g_handler;
std::atomic<bool> g_installed{false};
}  // namespace

void set_progress_handler(std::function<void()> handler) {
  g_installed.store(false, std::memory_order_release);
  g_handler = std::move(handler);
  g_installed.store(static_cast<bool>(g_handler), std::memory_order_release);
}

void progress_tick() {
  if (g_installed.load(std::memory_order_acquire)) g_handler();
}

}  // namespace hexflow
