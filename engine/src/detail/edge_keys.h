/// detail: 64-bit undirected edge keys and reductions over sorted key arrays (engine-internal).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/geometry.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::detail {

inline std::uint64_t edge_key(index_t a, index_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}
inline index_t edge_key_lo(std::uint64_t k) { return static_cast<index_t>(k >> 32); }
inline index_t edge_key_hi(std::uint64_t k) { return static_cast<index_t>(k & 0xffffffffu); }

/// Number of distinct values in a sorted array.
inline std::size_t count_unique(std::span<const std::uint64_t> sorted) {
  return deterministic_sum(sorted.size(), std::size_t{0},
                           [&](std::size_t i) -> std::size_t { return i == 0 || sorted[i] != sorted[i - 1]; });
}

/// Mean length of the distinct edges of a sorted key array (deterministic).
inline double mean_unique_edge_length(std::span<const std::uint64_t> sorted, std::span<const Vec3> points) {
  const std::size_t n = count_unique(sorted);
  if (n == 0) return 0.0;
  const double sum = deterministic_sum(sorted.size(), 0.0, [&](std::size_t i) {
    if (i != 0 && sorted[i] == sorted[i - 1]) return 0.0;
    return (points[edge_key_lo(sorted[i])] - points[edge_key_hi(sorted[i])]).norm();
  });
  return sum / static_cast<double>(n);
}

}  // namespace hexflow::detail
