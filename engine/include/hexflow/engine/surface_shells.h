/// The shells (connected components) of a closed, manifold, consistently oriented surface
/// without self-intersections, and whether they nest into one solid: a solid with cavities is
/// bounded by an outward outer shell and inward cavity shells; a shell inside another with the
/// same orientation (or outside all others and inward) bounds nothing sensible.
#pragma once
#include <string>
#include <vector>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow {

struct SurfaceShells {
  std::size_t count = 0;
  /// Per shell, a point strictly inside the void each cavity shell encloses (TetGen's hole
  /// points): the side its normals face, where the surface winds 0 times.
  std::vector<Vec3> cavity_points;
  /// Empty when the shells nest into a solid; else what is wrong, naming a triangle.
  std::string problem;
};

/// Per shell, the generalized winding number of the whole surface is evaluated just inside and
/// just outside its largest triangle (offset along the normal by less than half the distance to
/// any other triangle): a solid has 1 inside and 0 outside every shell. O(shells x triangles),
/// pruned by the shells' bounding boxes, parallel over shells, deterministic.
SurfaceShells analyze_shells(const TriSurface& surface);

/// Generalized winding number of the (closed) surface around p: the sum of the triangles' signed
/// solid angles over 4 pi.
double winding_number(const TriSurface& surface, const Vec3& p);

}  // namespace hexflow
