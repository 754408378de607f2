/// Singular triangles and tets of a parameterization (paper Definitions 2 and 3,
/// algorithms.md §2): exact, table-based tests on the cube rotations and integer translations.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "hexflow/kernels/pointset/edge_transport.h"
#include "hexflow/kernels/pointset/mesh_triangles.h"

namespace hexflow::kernels {

using IVec3 = std::array<std::int32_t, 3>;

/// 1 where R_ij R_jk R_ki != I (i < j < k): the frame field turns around the triangle.
std::vector<std::uint8_t> ff_singular_triangles(const MeshTriangles& tris, const std::vector<CubeRotation>& rotation);

/// 1 where a FF-regular triangle has t_ij + R_ij t_jk != t_ik: the integer grid jumps around it.
std::vector<std::uint8_t> pgp_singular_triangles(const MeshTriangles& tris, const std::vector<CubeRotation>& rotation,
                                                 const std::vector<IVec3>& translation,
                                                 const std::vector<std::uint8_t>& ff_singular);

/// Per tet: bit lf set when its facet lf lies on a singular triangle (flags: 1 = singular).
std::vector<std::uint8_t> singular_facet_mask(const MeshTriangles& tris, std::size_t num_tets,
                                              const std::vector<std::uint8_t>& singular);

}  // namespace hexflow::kernels
