#include "core_round_trip.h"

#include <oneapi/tbb/parallel_invoke.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <vector>

namespace hexflow::bench {

namespace {

using Clock = std::chrono::steady_clock;

// Spins until `done()` or the deadline; false on the deadline.
template <class F>
bool spin_until(F&& done, Clock::time_point deadline) {
  for (unsigned k = 1;; ++k) {
    if (done()) return true;
    if (k % 1024 == 0 && Clock::now() > deadline) return false;
  }
}

}  // namespace

std::optional<double> core_round_trip_ns(int trips) {
  // The line that travels, and a flag each side raises once it runs: the two tasks spin, so
  // either may give up (a second) when the other never starts (both queued on one thread).
  struct alignas(64) Line {
    std::atomic<int> value{0};
  };
  struct alignas(64) Flags {
    std::atomic<int> started{0};
    std::atomic<bool> abandoned{false};
  };
  Line line;
  Flags flags;
  std::vector<double> batches;
  bool ok = true;
  oneapi::tbb::task_arena arena(2);
  arena.execute([&] {
    oneapi::tbb::parallel_invoke(
        [&] {  // the caller: writes odd values, waits for the even answer
          flags.started.fetch_add(1);
          const auto deadline = Clock::now() + std::chrono::seconds(1);
          if (!spin_until([&] { return flags.started.load() == 2; }, deadline) || flags.abandoned.load()) {
            flags.abandoned = true;  // no answerer (or it gave up first)
            ok = false;
            return;
          }
          int v = 0;
          for (int b = 0; b < 5 && ok; ++b) {
            const auto t0 = Clock::now();
            for (int i = 0; i < trips / 5; ++i) {
              line.value.store(++v, std::memory_order_release);
              const int want = ++v;
              if (!spin_until([&] { return line.value.load(std::memory_order_acquire) == want; }, t0 + std::chrono::seconds(5))) {
                ok = false;
                break;
              }
            }
            batches.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / (trips / 5));
          }
          flags.abandoned = true;  // releases the answerer
        },
        [&] {  // the answerer: turns each odd value into the next even one
          flags.started.fetch_add(1);
          const auto deadline = Clock::now() + std::chrono::seconds(1);
          if (!spin_until([&] { return flags.started.load() == 2; }, deadline)) {
            flags.abandoned = true;  // the caller has not started: it will see this and leave
            return;
          }
          int seen = 0;
          while (!flags.abandoned.load()) {
            const int v = line.value.load(std::memory_order_acquire);
            if (v != seen && v % 2 == 1) {
              seen = v + 1;
              line.value.store(seen, std::memory_order_release);
            }
          }
        });
  });
  if (!ok || batches.empty()) return std::nullopt;
  std::sort(batches.begin(), batches.end());
  return batches[batches.size() / 2];
}

}  // namespace hexflow::bench
