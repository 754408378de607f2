// run_lockstep: every lane once per phase, phases in order, a phase's writes seen by the next,
// at any number of threads (one included), nested, and with exceptions.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <array>
#include <atomic>
#include <stdexcept>
#include <vector>

#include "hexflow/engine/lockstep.h"

namespace hexflow {
namespace {

// Runs `phases` phases of `lanes` lanes; each lane writes a value that the next phase's
// neighbouring lane reads with plain loads (ThreadSanitizer checks the ordering). Returns the
// number of failed checks.
int run_checked(std::size_t lanes, std::uint64_t phases) {
  std::vector<std::atomic<int>> runs(lanes * phases);
  // Two generations: phase k writes written[k % 2], phase k + 1 reads it.
  std::array<std::vector<std::uint64_t>, 2> written{std::vector<std::uint64_t>(lanes, ~std::uint64_t{0}),
                                                    std::vector<std::uint64_t>(lanes, ~std::uint64_t{0})};
  std::atomic<std::uint64_t> finished{0};  // phases whose between() has run
  std::atomic<int> failures{0};
  run_lockstep(
      lanes,
      [&](std::uint64_t phase, std::size_t lane) {
        if (phase >= phases || lane >= lanes || finished.load() != phase) ++failures;
        if (phase >= phases || lane >= lanes) return;
        ++runs[phase * lanes + lane];
        // The neighbour's value from the previous phase: written before between(phase - 1).
        const std::size_t other = (lane + 1) % lanes;
        const std::uint64_t seen = written[(phase + 1) % 2][other];
        if (seen != (phase == 0 ? ~std::uint64_t{0} : (phase - 1) * lanes + other)) ++failures;
        written[phase % 2][lane] = phase * lanes + lane;
      },
      [&](std::uint64_t phase) {
        for (std::size_t lane = 0; lane < lanes; ++lane)
          if (runs[phase * lanes + lane].load() != 1) ++failures;
        finished.store(phase + 1);
        return phase + 1 < phases;
      });
  if (finished.load() != phases) ++failures;
  return failures.load();
}

TEST(Lockstep, EveryLaneOncePerPhaseInOrder) {
  for (std::size_t lanes : {1, 2, 3, 8})
    for (std::uint64_t phases : {1, 2, 1000}) EXPECT_EQ(run_checked(lanes, phases), 0) << lanes << " lanes, " << phases << " phases";
}

TEST(Lockstep, OneThreadRunsEveryLane) {
  // In an arena of one, the first task runs all the lanes; the others find the loop finished.
  oneapi::tbb::task_arena one(1);
  one.execute([] { EXPECT_EQ(run_checked(4, 500), 0); });
  const oneapi::tbb::global_control limit(oneapi::tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(run_checked(3, 500), 0);
}

TEST(Lockstep, NestedRunsFinish) {
  // Loops started from inside a parallel loop, more of them than threads: a task waits only
  // for lanes another running thread has claimed, never for a task not yet started.
  std::atomic<int> failures{0};
  oneapi::tbb::parallel_for(0, 16, [&](int i) { failures += run_checked(2 + static_cast<std::size_t>(i % 3), 300); });
  EXPECT_EQ(failures.load(), 0);
}

TEST(Lockstep, ParallelLoopsInsideStepsFinish) {
  // Without isolation, a step waiting for its inner loop picked up a sibling lockstep task,
  // which spun for a phase that the waiting step held up (a hang within seconds; review).
  std::atomic<int> failures{0};
  oneapi::tbb::parallel_for(0, 8, [&](int) {
    std::atomic<long> sum{0};
    run_lockstep(
        3,
        [&](std::uint64_t, std::size_t) {
          oneapi::tbb::parallel_for(0, 64, [&](int i) { sum += i; });
        },
        [&](std::uint64_t phase) {
          oneapi::tbb::parallel_for(0, 16, [&](int i) { sum += i; });
          return phase < 200;
        });
    if (sum.load() != 201 * (3 * 2016 + 120)) ++failures;
  });
  EXPECT_EQ(failures.load(), 0);
}

TEST(Lockstep, ExceptionsReachTheCaller) {
  for (std::size_t lanes : {1, 2, 4}) {
    std::atomic<int> steps_after{0};
    EXPECT_THROW(run_lockstep(
                     lanes,
                     [&](std::uint64_t phase, std::size_t lane) {
                       if (phase == 7 && lane == lanes - 1) throw std::runtime_error("step");
                       if (phase > 7) ++steps_after;
                     },
                     [](std::uint64_t) { return true; }),
                 std::runtime_error);
    EXPECT_EQ(steps_after.load(), 0);
    EXPECT_THROW(run_lockstep(
                     lanes, [](std::uint64_t, std::size_t) {},
                     [](std::uint64_t phase) {
                       if (phase == 5) throw std::logic_error("between");
                       return true;
                     }),
                 std::logic_error);
  }
}

}  // namespace
}  // namespace hexflow
