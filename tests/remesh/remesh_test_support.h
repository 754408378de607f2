// Point sets and brute-force references for the remesh tests.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow::test {

/// Grid points of spacing h in [0,nx h] x [0,ny h] x [0,nz h] (x fastest), flagged 1 when on a face.
struct GridPoints {
  std::vector<Vec3> points;
  std::vector<std::uint8_t> on_boundary;
};
GridPoints box_grid(int nx, int ny, int nz, double h);

/// Grid points of spacing h (from origin) kept where inside(p) holds.
std::vector<Vec3> grid_points_where(const BoundingBox& box, double h, const std::function<bool(const Vec3&)>& inside);

/// Applies x -> R x + t to points.
void transform(std::vector<Vec3>& points, const Eigen::Matrix3d& r, const Vec3& t);

/// The sampling of Algorithm 1 (barycentric grid, n = ceil(longest edge / spacing)), corners included.
std::vector<Vec3> brute_samples(const TriSurface& s, double spacing);
/// max over q of the distance from q to the triangles, by checking every triangle.
double brute_max_distance(const std::vector<Vec3>& q, const std::vector<Vec3>& points, const std::vector<Tri>& tris);

/// Unique vertices referenced by the triangles.
std::size_t referenced_vertices(const TriSurface& s);

/// Deterministic pseudo-random number in [-1, 1] from an index and a stream id.
double hash_unit(std::uint64_t i, std::uint64_t stream);

}  // namespace hexflow::test
