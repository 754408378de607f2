/// Points on triangles at a given spacing: the sample set E of the refinement (Algorithm 1) and
/// of the mesh check's boundary distances.
#pragma once
#include <span>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow {

/// Per triangle, the barycentric grid with n = ceil(longest edge / spacing) subdivisions, so
/// that neighbouring samples are at most `spacing` apart; the corners are emitted once per
/// vertex (vertices first, then triangles in order). Deterministic order.
std::vector<Vec3> sample_triangles(std::span<const Vec3> points, std::span<const Tri> tris, double spacing);

/// The same grids without the corners, each sample with the index of its triangle in `tris`
/// (edge samples once per triangle): what the refinement caches per border triangle.
struct OwnedSamples {
  std::vector<Vec3> points;
  std::vector<index_t> tri;
};
OwnedSamples sample_triangle_interiors(std::span<const Vec3> points, std::span<const Tri> tris, double spacing);

}  // namespace hexflow
