/// Spatial (Morton, Z-order) keys and orders: the kernels whose cost is neighbour reads keep
/// those reads in cache by numbering their unknowns along a space-filling curve.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow {

/// Quantizes positions to 21 bits per axis of a box and interleaves the bits (x lowest).
class MortonCoder {
 public:
  explicit MortonCoder(const BoundingBox& box);
  std::uint64_t operator()(const Vec3& x) const;

 private:
  Vec3 lo_, scale_;
};

/// 0..n-1 sorted by (key[i], i): the order depends on the keys alone, at any thread count.
std::vector<index_t> order_by_key(std::span<const std::uint64_t> key);

/// The inverse of order_by_key: each element's position in that order.
std::vector<index_t> rank_by_key(std::span<const std::uint64_t> key);

}  // namespace hexflow
