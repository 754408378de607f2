#include "progress.h"

#include <fmt/format.h>

#include <algorithm>

#include "hexflow/engine/progress.h"

namespace hexflow::apps {

Progress::Progress(std::ostream& out, bool terminal, bool quiet, int num_stages)
    : out_(out), terminal_(terminal), quiet_(quiet), num_stages_(num_stages), last_print_ns_(0) {
  touch();
  if (!quiet_) set_progress_handler([this] { tick(); });
}

Progress::~Progress() {
  if (!quiet_) set_progress_handler({});
}

void Progress::begin(int stage, const std::string& name) {
  if (quiet_) return;
  std::lock_guard lock(mutex_);
  running_.emplace_back(name, clock::now());
  if (terminal_) {
    out_ << fmt::format("\r\033[K[{}/{}] {} ...", stage + 1, num_stages_, name) << std::flush;
  }  // plain output: one line per finished stage, and heartbeats while a long one runs
  touch();
}

void Progress::end(int stage, const std::string& name, double seconds) {
  if (quiet_) return;
  std::lock_guard lock(mutex_);
  std::erase_if(running_, [&](const auto& r) { return r.first == name; });
  out_ << fmt::format("{}[{}/{}] {:<16} {:8.2f} s\n", terminal_ ? "\r\033[K" : "", stage + 1, num_stages_, name,
                      seconds)
       << std::flush;
  touch();
}

void Progress::touch() {
  last_print_ns_.store(std::chrono::duration_cast<std::chrono::nanoseconds>(clock::now().time_since_epoch()).count(),
                       std::memory_order_relaxed);
}

void Progress::tick() {
  const auto now = clock::now();
  const double since =
      1e-9 * static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count() -
                                 last_print_ns_.load(std::memory_order_relaxed));
  if (since < (terminal_ ? 0.25 : 30.0)) return;  // cheap early exit, racy read is only a hint
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || running_.empty()) return;
  std::string line;
  for (const auto& [name, start] : running_)
    line += fmt::format("{}{} {:.1f} s", line.empty() ? "" : ", ", name,
                        std::chrono::duration<double>(now - start).count());
  if (terminal_)
    out_ << "\r\033[K  " << line << std::flush;
  else
    out_ << "  still running: " << line << "\n" << std::flush;
  touch();
}

}  // namespace hexflow::apps
