/// Dependent lanes: a few sequential processes that wait on one another's published progress,
/// run by whichever of oneTBB's threads join, so that none waits on a lane no thread runs.
#pragma once
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>

#include "hexflow/engine/errors.h"

namespace hexflow {

namespace detail {
inline void pause_once() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace detail

/// What a lane's run ended with: finished, or blocked on `on`, another lane whose progress it
/// needs (and which the thread then runs itself if no thread does).
struct LaneStop {
  bool finished = false;
  std::size_t on = 0;
};

/// The scheduler's side as a running lane sees it.
class LaneContext {
 public:
  /// Whether some thread runs lane q now: a lane waiting on one that no thread runs should stop
  /// at once (the thread will take q up), not spin.
  bool running(std::size_t q) const { return state_[q].value.load(std::memory_order_acquire) == kClaimed; }
  /// A lane threw: the others stop waiting.
  bool failed() const { return failed_.load(std::memory_order_acquire); }

 private:
  template <class Run>
  friend void run_lanes(std::size_t, Run&&);
  static constexpr int kFree = 0, kClaimed = 1, kFinished = 2;
  struct alignas(64) State {
    std::atomic<int> value{kFree};
  };
  std::unique_ptr<State[]> state_;
  std::atomic<bool> failed_{false};
};

/// Runs lanes 0..num_lanes-1 to their end: run(lane, context) advances a lane (keeping its own
/// position) until it finishes or must wait on another lane, and returns which. A lane is run by
/// one thread at a time, and whatever one run wrote is visible to the next run of that lane on
/// another thread (the claim is an acquire, the release a release). A thread whose lane blocks
/// releases it and takes up first the lane it waits on, then the first lane no thread runs,
/// counting from its task's own (the blocked one among them); so with fewer threads than lanes (a
/// busy pool, one thread) every lane still runs,
/// and run() must publish its progress before it returns a block. Deadlock-free when, of the
/// unfinished lanes, one can always go on without waiting (the greedy selection: the lane with the
/// smallest next candidate). A throwing run stops the others; the exception reaches the caller.
template <class Run>
void run_lanes(std::size_t num_lanes, Run&& run) {
  HEXFLOW_ASSERT(num_lanes >= 1);
  LaneContext ctx;
  ctx.state_.reset(new LaneContext::State[num_lanes]);
  std::atomic<std::size_t> finished{0};
  auto claim = [&](std::size_t lane) {
    int expected = LaneContext::kFree;
    // A plain read first: no store into a line another thread holds.
    return ctx.state_[lane].value.load(std::memory_order_relaxed) == LaneContext::kFree &&
           ctx.state_[lane].value.compare_exchange_strong(expected, LaneContext::kClaimed, std::memory_order_acq_rel);
  };
  auto worker = [&](std::size_t home) {
    std::size_t want = home, last = num_lanes;
    // idle: how many times in a row this thread found nothing to run, or only the lane that had
    // just blocked: then it yields, so that the lane waited on gets the core (more threads than
    // cores).
    for (int idle = 0; finished.load(std::memory_order_acquire) < num_lanes && !ctx.failed();) {
      std::size_t lane = num_lanes;
      if (claim(want)) lane = want;
      for (std::size_t k = 0; lane == num_lanes && k < num_lanes; ++k)
        if (claim((home + k) % num_lanes)) lane = (home + k) % num_lanes;
      if (lane == num_lanes || lane == last) {
        if (++idle < 64) detail::pause_once();
        else std::this_thread::yield();
      } else {
        idle = 0;
      }
      if (lane == num_lanes) {  // every unfinished lane runs elsewhere
        want = home;
        last = num_lanes;
        continue;
      }
      LaneStop stop;
      try {
        // Isolated: a parallel algorithm inside run() must not pick up a sibling lane's task.
        stop = oneapi::tbb::this_task_arena::isolate([&] { return run(lane, static_cast<const LaneContext&>(ctx)); });
      } catch (...) {
        ctx.failed_.store(true, std::memory_order_release);
        throw;
      }
      if (stop.finished) {
        ctx.state_[lane].value.store(LaneContext::kFinished, std::memory_order_release);
        finished.fetch_add(1, std::memory_order_acq_rel);
        want = home;
        last = num_lanes;
        continue;
      }
      HEXFLOW_ASSERT(stop.on < num_lanes && stop.on != lane);
      ctx.state_[lane].value.store(LaneContext::kFree, std::memory_order_release);
      want = stop.on;
      last = lane;
    }
  };
  if (num_lanes == 1) {
    ctx.state_[0].value.store(LaneContext::kClaimed, std::memory_order_relaxed);
    const LaneStop stop = run(std::size_t{0}, static_cast<const LaneContext&>(ctx));
    HEXFLOW_ASSERT(stop.finished);
    return;
  }
  // One task per lane (static partitioner: at most one chunk per thread); a task that finds
  // every lane finished or running ends.
  oneapi::tbb::parallel_for(std::size_t{0}, num_lanes, worker, oneapi::tbb::static_partitioner{});
}

}  // namespace hexflow
