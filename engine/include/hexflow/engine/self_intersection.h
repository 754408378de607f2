/// Self-intersection test of a triangle surface: pairs of triangles that meet anywhere other than
/// in the vertices and edges they share (crossing, touching, or folded over a shared edge).
#pragma once
#include <utility>
#include <vector>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow {

struct SelfIntersections {
  std::size_t count = 0;                               ///< intersecting pairs
  std::vector<std::pair<index_t, index_t>> examples;   ///< the first pairs (i < j, sorted), at most 16
};

/// BVH-accelerated, parallel over triangles, deterministic. Orientation tests are floating-point
/// filtered (engine orient3d): exact contacts are reported as intersections.
SelfIntersections find_self_intersections(const TriSurface& surface);

/// Whether two triangles intersect beyond their shared vertices (given as local index pairs).
bool triangles_intersect(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b);

namespace detail {
/// The same answer without the projection shortcuts that prove most nearby pairs apart cheaply:
/// the reference the tests hold them to.
bool triangles_intersect_without_shortcuts(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b);
}  // namespace detail

}  // namespace hexflow
