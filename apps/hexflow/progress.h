/// detail: stage progress for long commands. On a terminal, one live line per stage with its
/// elapsed time, refreshed by the kernels' progress ticks; otherwise plain lines (stage start,
/// end, and a heartbeat every 30 s); nothing when quiet. Thread-safe (stages may overlap).
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

namespace hexflow::apps {

class Progress {
 public:
  Progress(std::ostream& out, bool terminal, bool quiet, int num_stages);
  ~Progress();  ///< removes the tick handler
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void begin(int stage, const std::string& name);
  void end(int stage, const std::string& name, double seconds);

 private:
  void tick();
  using clock = std::chrono::steady_clock;
  std::ostream& out_;
  bool terminal_, quiet_;
  int num_stages_;
  std::mutex mutex_;  // printing only, never in a kernel's loop
  std::vector<std::pair<std::string, clock::time_point>> running_;
  std::atomic<std::int64_t> last_print_ns_;  // steady clock, read without the lock
  void touch();
};

}  // namespace hexflow::apps
