/// Grain sizes and deterministic reductions: results never depend on the thread count.
#pragma once
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <cstddef>

namespace hexflow {

/// Items per task for cheap per-element loops (one tet, one vertex, one facet).
inline constexpr std::size_t kGrainCheap = 4096;
/// Items per task for loops of tree queries (closest point, point location): ~microseconds each.
inline constexpr std::size_t kGrainQuery = 256;
/// Fixed block size of deterministic reductions: the summation tree depends only on n.
inline constexpr std::size_t kGrainReduce = 2048;

/// Sum of f(i) for 0 <= i < n, bitwise identical at any thread count: the range is split into
/// fixed blocks by parallel_deterministic_reduce, and blocks are added in a fixed tree.
template <class T, class F>
T deterministic_sum(std::size_t n, T zero, F&& f) {
  return oneapi::tbb::parallel_deterministic_reduce(
      oneapi::tbb::blocked_range<std::size_t>(0, n, kGrainReduce), zero,
      [&](const oneapi::tbb::blocked_range<std::size_t>& r, T acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) acc += f(i);
        return acc;
      },
      [](const T& a, const T& b) { return T(a + b); });
}

}  // namespace hexflow
