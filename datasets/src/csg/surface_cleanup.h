/// Sliver removal for the CSG parts' volume-to-mesh surfaces (private to the generator).
#pragma once
#include <cstddef>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow::datasets::csg {

struct SliverCleanup {
  std::size_t collapsed_edges = 0;  ///< needles: an edge shorter than min_edge, collapsed
  std::size_t flipped_edges = 0;    ///< caps: an angle above max_angle, its longest edge flipped
};

/// Adaptive volumeToMesh leaves slivers where merged polygons meet: edges a millionth of a voxel
/// long and caps (a vertex all but on the opposite edge), whose normals are noise. TetGen's
/// quality refinement packs points around each: the gear gave 1.1 M tets at size 0.05 and
/// 3.2 M at 0.0503. Each needle edge is collapsed to its midpoint and each cap's longest edge
/// flipped, shortest needles first, caps in triangle order, until none is left that can go.
/// A change is made only where it keeps the surface manifold (the link condition; a flip to an
/// edge that exists is refused) and turns no other triangle over. Serial and deterministic:
/// the slivers are few. Vertices a collapse removes stay in `s.points`, unreferenced.
SliverCleanup remove_slivers(TriSurface& s, double min_edge, double max_angle_degrees);

}  // namespace hexflow::datasets::csg
