#include "remesh_test_support.h"

#include <algorithm>
#include <cmath>

#include "hexflow/engine/aabb_queries.h"

namespace hexflow::test {

GridPoints box_grid(int nx, int ny, int nz, double h) {
  GridPoints g;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        g.points.emplace_back(i * h, j * h, k * h);
        const bool face = i == 0 || i == nx || j == 0 || j == ny || k == 0 || k == nz;
        g.on_boundary.push_back(face ? 1 : 0);
      }
  return g;
}

std::vector<Vec3> grid_points_where(const BoundingBox& box, double h, const std::function<bool(const Vec3&)>& inside) {
  std::vector<Vec3> out;
  const auto lo = (box.min / h).array().floor().cast<long>();
  const auto hi = (box.max / h).array().ceil().cast<long>();
  for (long k = lo[2]; k <= hi[2]; ++k)
    for (long j = lo[1]; j <= hi[1]; ++j)
      for (long i = lo[0]; i <= hi[0]; ++i) {
        const Vec3 p(static_cast<double>(i) * h, static_cast<double>(j) * h, static_cast<double>(k) * h);
        if (inside(p)) out.push_back(p);
      }
  return out;
}

void transform(std::vector<Vec3>& points, const Eigen::Matrix3d& r, const Vec3& t) {
  for (Vec3& p : points) p = r * p + t;
}

std::vector<Vec3> brute_samples(const TriSurface& s, double spacing) {
  std::vector<Vec3> out;
  for (const Tri& f : s.tris) {
    const Vec3 a = s.points[f[0]], b = s.points[f[1]], c = s.points[f[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) out.push_back(a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a));
  }
  return out;
}

double brute_max_distance(const std::vector<Vec3>& q, const std::vector<Vec3>& points, const std::vector<Tri>& tris) {
  double worst = 0;
  for (const Vec3& p : q) {
    double best = std::numeric_limits<double>::infinity();
    for (const Tri& f : tris)
      best = std::min(best, (p - closest_point_on_triangle(p, points[f[0]], points[f[1]], points[f[2]]).point).squaredNorm());
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

std::size_t referenced_vertices(const TriSurface& s) {
  std::vector<char> used(s.points.size(), 0);
  for (const Tri& f : s.tris)
    for (index_t v : f) used[v] = 1;
  return static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
}

double hash_unit(std::uint64_t i, std::uint64_t stream) {
  std::uint64_t x = i * 0x9E3779B97F4A7C15ull + stream * 0xBF58476D1CE4E5B9ull + 0x94D049BB133111EBull;
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) / static_cast<double>(1ull << 52) - 1.0;
}

}  // namespace hexflow::test
