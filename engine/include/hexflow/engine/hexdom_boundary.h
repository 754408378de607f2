/// The boundary of a hex-dominant mesh as a triangle surface (for distances to another surface).
#pragma once
#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/surface_mesh.h"

namespace hexflow {

/// Faces that no other cell shares, outward: triangles as they are, quads fanned around their
/// centroid (appended to the points), as cell_volume measures them. A quad against two triangles
/// of neighbouring cells (either diagonal) is inside, as the mesh check tolerates it. Points: the
/// mesh's, then the centroids; deterministic order (cells in kAllCellTypes order).
TriSurface hexdom_boundary_surface(const HexDomMesh& mesh);

}  // namespace hexflow
