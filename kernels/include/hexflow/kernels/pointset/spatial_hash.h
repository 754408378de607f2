/// Deduplication of nearly coincident points (the lattice points found by several tets) with a
/// spatial hash: cells of side <= tolerance / sqrt(3) keyed by their quantized position, each
/// holding the smallest point id in it. Every point then maps to the smallest cell minimum
/// within the tolerance among its 27 neighbouring cells, and chains are followed to a fixed
/// point. The result depends only on the points and their order, never on the thread count.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow::kernels {

struct Deduplication {
  std::vector<std::uint32_t> representative;  ///< per input point: the kept point (input id) it merges into
  std::vector<std::uint32_t> kept;            ///< input ids of the kept points, increasing
};

/// Points closer than `tolerance` (at least those closer than tolerance / sqrt(3)) merge into the
/// one with the smallest id. Cells are enlarged to keep 2^20 cells per axis at most.
Deduplication deduplicate_points(std::span<const Vec3> points, double tolerance);

}  // namespace hexflow::kernels
