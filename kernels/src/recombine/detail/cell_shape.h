// detail: the part of a candidate that rules 2-4 of the compatibility test read, on one cache line.
#pragma once
#include <array>
#include <cstdint>

#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::kernels::detail {

/// A candidate's corners, type and face diagonals (no tets): the selection keeps one per accepted
/// cell, side by side, so that testing a neighbour costs one cache line instead of two of a
/// Candidate's scattered across the sorted list.
struct alignas(64) CellShape {
  std::array<index_t, 8> corners;
  std::array<std::uint8_t, 6> diagonals;
  CellType type;
};

inline CellShape shape_of(const Candidate& c) { return {c.corners, c.diagonals, c.type}; }

/// incompatible() for two cells known to share no tet (rule 1 decided elsewhere): rules 2-4 only.
bool incompatible_shapes(const CellShape& a, const CellShape& b);

}  // namespace hexflow::kernels::detail
