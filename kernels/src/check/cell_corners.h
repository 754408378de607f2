/// Corner tets of the reference cells: at each corner, the corner and its edge neighbours, in
/// the order that is positive for the undistorted cell. A cell whose corner tets are all
/// positive is not inverted anywhere (the corner Jacobians of finite-element codes).
#pragma once
#include <array>
#include <cstdint>
#include <span>

#include "hexflow/engine/cell_tables.h"

namespace hexflow::kernels::detail {

using CornerTet = std::array<std::uint8_t, 4>;

/// Hex: 8 corners; prism: 6; pyramid: the 4 base corners (the apex, with four edges, is covered
/// by them); tet: the tet itself.
std::span<const CornerTet> corner_tets(CellType type);

}  // namespace hexflow::kernels::detail
