// run_lanes: lanes that wait on each other all finish, a run's state reaches the next run of the
// same lane on another thread, at any number of threads (one included, and more lanes than
// cores), and a throwing lane stops the others.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <vector>

#include "hexflow/engine/lanes.h"

namespace hexflow {
namespace {

// `lanes` lanes of `steps` steps; step i of lane p needs step i - 1 of lane p + 1 (a ring: the
// lane furthest behind can always go on). Each lane's state is plain memory, written in one run
// and read in the next (ThreadSanitizer checks the hand-over); progress is published through
// atomics. Returns the number of failed checks.
int run_ring(std::size_t lanes, std::size_t steps, int spin_limit) {
  struct alignas(64) Lane {
    std::size_t next = 0;              // plain: only the lane's own runs touch it
    std::vector<std::size_t> trace;    // the neighbour's progress seen at each step
    std::atomic<std::size_t> done{0};  // published
  };
  std::unique_ptr<Lane[]> lane(new Lane[lanes]);
  std::atomic<int> failures{0};
  std::atomic<std::size_t> running_runs{0};
  run_lanes(lanes, [&](std::size_t p, const LaneContext& ctx) -> LaneStop {
    if (running_runs.fetch_add(1) >= lanes) ++failures;  // more runs at once than lanes
    Lane& me = lane[p];
    const std::size_t q = (p + 1) % lanes;
    for (; me.next < steps; ++me.next) {
      std::size_t seen = lane[q].done.load(std::memory_order_acquire);
      for (int spins = 0; lanes > 1 && me.next > 0 && seen < me.next; ++spins) {  // needs q's step next - 1
        if (spins >= spin_limit || !ctx.running(q) || ctx.failed()) {
          running_runs.fetch_sub(1);
          return {false, q};
        }
        seen = lane[q].done.load(std::memory_order_acquire);
      }
      me.trace.push_back(seen);
      me.done.store(me.next + 1, std::memory_order_release);
    }
    running_runs.fetch_sub(1);
    return {true, 0};
  });
  for (std::size_t p = 0; p < lanes; ++p) {
    if (lane[p].next != steps || lane[p].trace.size() != steps || lane[p].done.load() != steps) ++failures;
    for (std::size_t i = 1; i < lane[p].trace.size() && lanes > 1; ++i)
      if (lane[p].trace[i] < i) ++failures;
  }
  return failures.load();
}

TEST(Lanes, RingOfDependentLanesFinishes) {
  EXPECT_EQ(run_ring(1, 1000, 64), 0);
  EXPECT_EQ(run_ring(2, 20000, 64), 0);
  EXPECT_EQ(run_ring(3, 5000, 0), 0);  // blocks at once: every wait goes through the scheduler
}

// One thread runs every lane: each block hands the thread to the lane waited on.
TEST(Lanes, OneThreadRunsThemAll) {
  oneapi::tbb::task_arena one(1);
  one.execute([&] {
    EXPECT_EQ(run_ring(2, 5000, 1 << 20), 0);  // spinning would never end: no other thread
    EXPECT_EQ(run_ring(5, 2000, 16), 0);
  });
}

// More lanes (and threads) than this machine has cores.
TEST(Lanes, MoreLanesThanCores) {
  oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, 8);
  oneapi::tbb::task_arena eight(8);
  eight.execute([&] { EXPECT_EQ(run_ring(8, 3000, 256), 0); });
}

// Lane 0 throws; the others wait on it (spinning while it runs, blocked on it when it does not)
// until it fails. On one thread, on two, and with more lanes than threads.
TEST(Lanes, ThrowingLaneStopsTheOthers) {
  for (int threads : {1, 2, 3}) {
    oneapi::tbb::task_arena arena(threads);
    arena.execute([&] {
      for (std::size_t lanes : {1, 2, 4}) {
        std::atomic<std::size_t> progress{0};
        EXPECT_THROW(run_lanes(lanes,
                               [&](std::size_t p, const LaneContext& ctx) -> LaneStop {
                                 if (p == 0) {
                                   while (progress.fetch_add(1) < 100) hexflow::detail::pause_once();
                                   throw std::runtime_error("lane 0");
                                 }
                                 while (!ctx.failed() && ctx.running(0)) hexflow::detail::pause_once();
                                 return {false, 0};
                               }),
                     std::runtime_error)
            << lanes << " lanes on " << threads << " threads";
      }
    });
  }
}

}  // namespace
}  // namespace hexflow
