/// Structured grids: the models whose counts are known exactly (tests, benchmarks).
#pragma once
#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::datasets {

/// How each grid cube is cut into tets. Both are conforming across cube faces.
enum class CubeSplit {
  Kuhn6,         ///< 6 tets around the main diagonal 0-6 of every cube
  Alternating5,  ///< 5 tets (a central one plus 4 corners), mirrored in a checkerboard
};

/// nx x ny x nz cubes of edge h from origin: (nx+1)(ny+1)(nz+1) vertices (x fastest), every tet
/// positively oriented. Kuhn6 gives 6 nx ny nz tets, Alternating5 gives 5 nx ny nz.
TetMesh make_structured_grid(index_t nx, index_t ny, index_t nz, double h = 1.0, const Vec3& origin = Vec3::Zero(),
                             CubeSplit split = CubeSplit::Kuhn6);

/// The same grid as hexahedra (VTK order).
HexDomMesh make_hex_grid(index_t nx, index_t ny, index_t nz, double h = 1.0, const Vec3& origin = Vec3::Zero());

}  // namespace hexflow::datasets
