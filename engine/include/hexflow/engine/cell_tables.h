/// Reference tables for every cell type: local vertex order, outward faces, edges, and the
/// vertex permutations to and from each file format. hexflow's own order is VTK's
/// (VTK User's Guide, "VTK File Formats", linear cell types 10, 12, 13, 14):
///
///   tet     0-1-2-3, det(p1-p0, p2-p0, p3-p0) > 0.
///   hex     0-1-2-3 bottom quad, counter-clockwise seen from the top 4-5-6-7 (4 above 0):
///           unit cube 0:(0,0,0) 1:(1,0,0) 2:(1,1,0) 3:(0,1,0) 4:(0,0,1) 5:(1,0,1) 6:(1,1,1) 7:(0,1,1).
///   prism   VTK wedge: 0-1-2 triangle whose right-hand normal points away from 3-4-5; 3 above 0,
///           4 above 1, 5 above 2: 0:(0,0,0) 1:(0,1,0) 2:(1,0,0) 3:(0,0,1) 4:(0,1,1) 5:(1,0,1).
///   pyramid 0-1-2-3 base quad whose right-hand normal points at the apex 4.
///
/// Gmsh (reference manual, "Node ordering") and Medit (P.L. George's conventions, as in the
/// libMeshb specification) use the same orders except for prisms, whose bottom triangle turns
/// the other way (triedron 01, 02, 03 direct): they are the VTK wedge with 1<->2 and 4<->5.
#pragma once
#include <array>
#include <cstdint>
#include <span>

#include "hexflow/engine/geometry.h"

namespace hexflow {

enum class CellType : std::uint8_t { Tet = 0, Hex = 1, Prism = 2, Pyramid = 3 };
inline constexpr std::array<CellType, 4> kAllCellTypes = {CellType::Hex, CellType::Prism, CellType::Pyramid,
                                                         CellType::Tet};

/// A face of a reference cell: 3 or 4 local vertices, counter-clockwise seen from outside.
struct CellFace {
  std::uint8_t size;
  std::array<std::uint8_t, 4> v;
};

struct CellInfo {
  const char* name;           ///< "tetrahedron", "hexahedron", "prism", "pyramid"
  std::uint8_t num_vertices;
  std::span<const CellFace> faces;
  std::span<const std::array<std::uint8_t, 2>> edges;
  std::span<const std::uint8_t> to_gmsh;  ///< gmsh_vertex[i] = ours[to_gmsh[i]]; the same for Medit
  std::uint8_t vtk_type;                  ///< VTK cell type id
  std::uint8_t gmsh_type;                 ///< Gmsh element type id
};
const CellInfo& cell_info(CellType type);

/// Outward facets of a positive tet: facet lf is opposite local vertex lf.
inline constexpr std::array<std::array<std::uint8_t, 3>, 4> kTetFacetVerts = {{{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};
inline constexpr std::array<std::array<std::uint8_t, 2>, 6> kTetEdges = {{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
/// Local vertex pair -> its local edge in kTetEdges (6 on the diagonal: no edge).
inline constexpr std::uint8_t kTetLocalEdge[4][4] = {{6, 0, 1, 2}, {0, 6, 3, 4}, {1, 3, 6, 5}, {2, 4, 5, 6}};
static_assert([] {
  for (std::uint8_t e = 0; e < 6; ++e)
    if (kTetLocalEdge[kTetEdges[e][0]][kTetEdges[e][1]] != e || kTetLocalEdge[kTetEdges[e][1]][kTetEdges[e][0]] != e)
      return false;
  return true;
}());

/// Volume of a cell by the divergence theorem over its faces, each face fanned around its
/// centroid (exact for planar faces; for warped quads, the volume of that triangulated hull).
double cell_volume(CellType type, std::span<const Vec3> points, std::span<const index_t> verts);

}  // namespace hexflow
