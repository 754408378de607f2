#include "hexflow/engine/surface_samples.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "hexflow/engine/errors.h"

namespace hexflow {

namespace {
std::size_t subdivisions(const Vec3& a, const Vec3& b, const Vec3& c, double spacing) {
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  const double n = std::ceil(longest / spacing);
  if (!(n < 1e4)) throw GeometryError("a triangle is too long for the sample spacing");
  return std::max<std::size_t>(1, static_cast<std::size_t>(n));
}
// Grid points of one triangle minus its 3 corners.
std::size_t count_of(std::size_t n) { return (n + 1) * (n + 2) / 2 - 3; }
}  // namespace

namespace {
// Per triangle, its subdivision count; offset[t] = first slot of triangle t's samples.
std::vector<std::size_t> grid_sizes(std::span<const Vec3> points, std::span<const Tri> tris, double spacing) {
  HEXFLOW_ASSERT(spacing > 0);
  std::vector<std::size_t> n(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Tri& f = tris[t];
    n[t] = subdivisions(points[f[0]], points[f[1]], points[f[2]], spacing);
  }
  return n;
}

// Writes every triangle's grid minus its corners at out[offset[t]...].
void fill_grids(std::span<const Vec3> points, std::span<const Tri> tris, const std::vector<std::size_t>& n,
                const std::vector<std::size_t>& offset, std::vector<Vec3>& out, index_t* owner) {
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, tris.size(), 64),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t t = r.begin(); t != r.end(); ++t) {
                                const Vec3& a = points[tris[t][0]];
                                const Vec3 ab = points[tris[t][1]] - a, ac = points[tris[t][2]] - a;
                                const std::size_t m = n[t];
                                const double inv = 1.0 / static_cast<double>(m);
                                std::size_t o = offset[t];
                                for (std::size_t i = 0; i <= m; ++i)
                                  for (std::size_t j = 0; i + j <= m; ++j) {
                                    if ((i == 0 && j == 0) || i == m || j == m) continue;
                                    if (owner) owner[o] = static_cast<index_t>(t);
                                    out[o++] = a + (static_cast<double>(i) * inv) * ab + (static_cast<double>(j) * inv) * ac;
                                  }
                              }
                            });
}
}  // namespace

std::vector<Vec3> sample_triangles(std::span<const Vec3> points, std::span<const Tri> tris, double spacing) {
  const std::vector<std::size_t> n = grid_sizes(points, tris, spacing);
  std::vector<std::uint8_t> used(points.size(), 0);
  for (const Tri& f : tris)
    for (index_t v : f) used[v] = 1;
  std::size_t nv = 0;
  for (std::size_t v = 0; v < points.size(); ++v) nv += used[v];
  std::vector<std::size_t> offset(tris.size() + 1);
  offset[0] = nv;
  for (std::size_t t = 0; t < tris.size(); ++t) offset[t + 1] = offset[t] + count_of(n[t]);
  std::vector<Vec3> out(offset.back());
  std::size_t k = 0;
  for (std::size_t v = 0; v < points.size(); ++v)
    if (used[v]) out[k++] = points[v];
  fill_grids(points, tris, n, offset, out, nullptr);
  return out;
}

OwnedSamples sample_triangle_interiors(std::span<const Vec3> points, std::span<const Tri> tris, double spacing) {
  const std::vector<std::size_t> n = grid_sizes(points, tris, spacing);
  std::vector<std::size_t> offset(tris.size() + 1, 0);
  for (std::size_t t = 0; t < tris.size(); ++t) offset[t + 1] = offset[t] + count_of(n[t]);
  OwnedSamples s;
  s.points.resize(offset.back());
  s.tri.resize(offset.back());
  fill_grids(points, tris, n, offset, s.points, s.tri.data());
  return s;
}

}  // namespace hexflow
