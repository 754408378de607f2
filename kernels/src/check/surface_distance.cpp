#include "hexflow/kernels/check/surface_distance.h"

#include <oneapi/tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

#include "hexflow/engine/aabb_queries.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/surface_samples.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;

// The largest distance from the samples to the tree (max is exact: any split gives the same).
double max_distance(const std::vector<Vec3>& samples, const TriangleBvh& tree) {
  const double sq = oneapi::tbb::parallel_reduce(
      Range(0, samples.size(), kGrainQuery), 0.0,
      [&](const Range& r, double acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) acc = std::max(acc, tree.closest_point(samples[i]).sq_dist);
        return acc;
      },
      [](double a, double b) { return std::max(a, b); });
  return std::sqrt(sq);
}
}  // namespace

SurfaceDistances surface_distances(const TriSurface& surface, const TriSurface& reference, double spacing,
                                   double max_samples) {
  if (!(spacing > 0) || !std::isfinite(spacing)) throw UsageError("the sample spacing must be positive and finite");
  if (surface.tris.empty() || reference.tris.empty()) throw GeometryError("a surface to measure has no triangles");
  SurfaceDistances d;
  // A triangle of longest edge L takes ~(L / spacing)^2 / 2 samples, however thin it is.
  double longest = 0, grid = 0;
  for (const TriSurface* s : {&surface, &reference})
    for (const Tri& t : s->tris) {
      double l = 0;
      for (int k = 0; k < 3; ++k) l = std::max(l, (s->points[t[(k + 1) % 3]] - s->points[t[k]]).norm());
      longest = std::max(longest, l);
      grid += l * l / 2;
    }
  spacing = std::max({spacing, longest / 9999, std::sqrt(grid / max_samples)});
  d.spacing = spacing;
  const std::vector<Vec3> a = sample_triangles(surface.points, surface.tris, spacing);
  const std::vector<Vec3> b = sample_triangles(reference.points, reference.tris, spacing);
  d.samples = a.size();
  d.reference_samples = b.size();
  d.to_reference = max_distance(a, TriangleBvh(reference.points, reference.tris));
  d.from_reference = max_distance(b, TriangleBvh(surface.points, surface.tris));
  return d;
}

}  // namespace hexflow::kernels
