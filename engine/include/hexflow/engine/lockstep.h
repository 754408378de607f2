/// Lanes in lockstep: a loop of short phases, each split into the same fixed lanes, with a
/// barrier of one atomic counter between phases instead of a fork-join per phase.
#pragma once
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <thread>

#include "hexflow/engine/errors.h"

namespace hexflow {

namespace detail {
inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace detail

/// Runs phase 0, 1, 2, ...: in each, step(phase, lane) once for every lane in [0, num_lanes);
/// when a phase's lanes have all returned, between(phase) runs once, on one thread, and returns
/// whether another phase follows. Everything a phase writes is visible to the next one's steps
/// and to between(); a phase's steps run concurrently, so they must not write what another lane
/// of the same phase reads.
///
/// Why: a fork-join of oneTBB costs microseconds; loops of thousands of phases of tens of
/// microseconds each (the greedy selection's rounds) spent a large share of their time in them.
/// Here a few oneTBB tasks (one per lane, in at most as many chunks as the arena has threads)
/// loop over the phases; a task claims its own lane first, then any lane left unclaimed, so a
/// phase never waits on a thread that has not joined: with one thread (a busy pool, an arena of
/// one) the first task runs every lane of every phase and the others find the loop finished. The
/// waits spin, then yield (they keep their thread busy: for phases of microseconds). Steps and
/// between() must not wait on other lanes; a parallel algorithm inside them is allowed (it runs
/// isolated, without help from the threads waiting here). If a step throws, no later phase starts and the exception
/// reaches the caller; steps of the same phase already claimed still run to their end. Lanes
/// change who runs a step, never the result a caller computes from per-lane state.
template <class Step, class Between>
void run_lockstep(std::size_t num_lanes, Step&& step, Between&& between) {
  HEXFLOW_ASSERT(num_lanes >= 1);
  if (num_lanes == 1) {
    for (std::uint64_t phase = 0;; ++phase) {
      step(phase, std::size_t{0});
      if (!between(phase)) return;
    }
  }
  struct alignas(64) Claim {
    std::atomic<std::uint64_t> next{0};  // the phase this lane can be claimed for
  };
  // On lines of their own: the waiting tasks read `phase` while the finishing ones update
  // `remaining`.
  struct alignas(64) Clock {
    std::atomic<std::uint64_t> phase{0};  // the phase now running; ~0 once finished
  };
  struct alignas(64) Count {
    std::atomic<std::size_t> remaining{0};  // lanes of that phase not yet returned
  };
  constexpr std::uint64_t kDone = ~std::uint64_t{0};
  const std::unique_ptr<Claim[]> claims(new Claim[num_lanes]);
  Clock clock;
  Count count;
  count.remaining.store(num_lanes, std::memory_order_relaxed);
  auto worker = [&](std::size_t home) {
    for (std::uint64_t waited_for = 0;;) {
      // Wait for a phase not seen yet (a late task starts at the current one).
      std::uint64_t phase = clock.phase.load(std::memory_order_acquire);
      for (int spins = 0; phase != kDone && phase < waited_for; phase = clock.phase.load(std::memory_order_acquire)) {
        if (spins < 256) {
          ++spins;
          detail::spin_pause();
        } else {
          std::this_thread::yield();
        }
      }
      if (phase == kDone) return;
      for (std::size_t k = 0; k < num_lanes; ++k) {
        const std::size_t lane = (home + k) % num_lanes;
        // A thrown step stops the claims (the steps of its phase already running still finish).
        if (clock.phase.load(std::memory_order_relaxed) == kDone) return;
        // A plain read first: no store into a line another task has claimed already.
        std::uint64_t expected = phase;
        if (claims[lane].next.load(std::memory_order_relaxed) != phase ||
            !claims[lane].next.compare_exchange_strong(expected, phase + 1, std::memory_order_relaxed))
          continue;
        try {
          // Isolated: a parallel algorithm inside may only take its own tasks while it waits, not
          // a sibling lockstep task (which would spin for a phase that this one holds up).
          oneapi::tbb::this_task_arena::isolate([&] { step(phase, lane); });
        } catch (...) {
          // The other tasks must not wait for a phase that never comes (this one's count never
          // reaches 0): they stop, and parallel_for hands this exception to the caller.
          clock.phase.store(kDone, std::memory_order_release);
          throw;
        }
        // The release half publishes this step's writes to the last lane's thread (a release
        // sequence on `remaining`), whose acquire half sees them all before between().
        if (count.remaining.fetch_sub(1, std::memory_order_acq_rel) == 1) {
          bool more = false;
          try {
            more = oneapi::tbb::this_task_arena::isolate([&] { return between(phase); });
          } catch (...) {
            clock.phase.store(kDone, std::memory_order_release);
            throw;
          }
          count.remaining.store(num_lanes, std::memory_order_relaxed);
          clock.phase.store(more ? phase + 1 : kDone, std::memory_order_release);
        }
      }
      waited_for = phase + 1;
    }
  };
  // One task per lane (the static partitioner runs them in at most one chunk per thread; a later
  // task of a chunk finds the loop finished); its affinity keeps a chunk (and so its home lane)
  // on the same thread from call to call where it can.
  oneapi::tbb::parallel_for(std::size_t{0}, num_lanes, worker, oneapi::tbb::static_partitioner{});
}

}  // namespace hexflow
