#include "hexflow/kernels/remesh/constrained_delaunay.h"

#include <oneapi/tbb/parallel_for.h>

#include <chrono>
#include <cmath>

#include "../tetgen/tetgen_adapter.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/surface_shells.h"
#include "hexflow/engine/surface_mesh.h"
#include "solid_classifier.h"

namespace hexflow::kernels {

namespace {
enum PointFate : std::uint8_t { kOnBorder, kInterior, kTooClose, kOutside };
}  // namespace

TPrimeResult constrained_delaunay(std::span<const Vec3> points, std::span<const Tri> border, const TPrimeParams& params) {
  if (border.empty()) throw GeometryError("the border has no triangles");
  if (const std::size_t v = first_out_of_range(points); v < points.size())
    throw GeometryError("point " + std::to_string(v) + " has a coordinate that is not finite or beyond +-1e100");
  TriSurface surface;
  surface.points.assign(points.begin(), points.end());
  surface.tris.assign(border.begin(), border.end());
  for (const Tri& t : surface.tris)
    for (index_t v : t)
      if (v >= points.size()) throw GeometryError("a border triangle refers to point " + std::to_string(v) + " of " + std::to_string(points.size()));
  const SurfaceCheck check = check_surface(surface);
  if (!check.is_closed_solid_boundary()) throw GeometryError("the border does not bound a solid: " + check.first_problem());
  if (!(check.signed_volume > 0)) throw GeometryError("the border is oriented inwards (negative volume)");
  // TetGen may crash rather than report intersecting facets: check first.
  const SelfIntersections si = find_self_intersections(surface);
  if (si.count) throw GeometryError("the border intersects itself (" + std::to_string(si.count) + " triangle pairs)");
  const SurfaceShells shells = analyze_shells(surface);  // cavities become TetGen holes
  if (!shells.problem.empty()) throw GeometryError("the border: " + shells.problem);

  TPrimeResult res;
  const double h = params.h > 0 ? params.h : average_edge_length(surface);
  const double min_dist = params.min_boundary_distance * h;
  std::vector<std::uint8_t> fate(points.size(), kOutside);
  for (const Tri& t : surface.tris)
    for (index_t v : t) fate[v] = kOnBorder;
  const detail::SolidClassifier solid(surface);
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, points.size(), kGrainQuery),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i) {
                                if (fate[i] == kOnBorder) continue;
                                bool in = false;
                                if (solid.far_side(points[i], min_dist, in)) {  // no query needed
                                  fate[i] = in ? kInterior : kOutside;
                                  continue;
                                }
                                const auto q = solid.query(points[i]);
                                // A point exactly on the border counts as too close, not as outside.
                                fate[i] = q.distance == 0 ? kTooClose
                                          : !q.inside     ? kOutside
                                          : q.distance < min_dist ? kTooClose
                                                                  : kInterior;
                              }
                            });
  std::vector<Vec3> kept;
  std::vector<index_t> local(points.size(), kInvalid);
  for (std::size_t i = 0; i < points.size(); ++i) {
    switch (fate[i]) {
      case kOnBorder: ++res.border_vertices; break;
      case kInterior: ++res.interior_points; break;
      case kTooClose: ++res.removed_interior; continue;
      default: ++res.removed_outside; continue;
    }
    local[i] = static_cast<index_t>(kept.size());
    kept.push_back(points[i]);
    res.source_point.push_back(static_cast<index_t>(i));
  }
  std::vector<Tri> tris(surface.tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) tris[t][k] = local[surface.tris[t][k]];

  // p: PLC; Y: no Steiner points on the border; M: no merging of coplanar facets or close
  // vertices; O0: no mesh optimization (flips/smoothing); J: keep input numbering; Q: quiet.
  res.switches = "pYMO0JQ";
  const auto start = std::chrono::steady_clock::now();
  detail::TetgenRun run = detail::run_tetgen_plc(kept, tris, res.switches, shells.cavity_points);
  res.tetgen_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (run.points_out.size() < kept.size())
    throw InternalError("TetGen returned fewer points than it was given", std::source_location::current());
  for (std::size_t i = 0; i < kept.size(); ++i)
    if (run.points_out[i] != kept[i])
      throw InternalError("TetGen renumbered the input points", std::source_location::current());
  res.steiner_points = run.points_out.size() - kept.size();
  res.source_point.resize(run.points_out.size(), kInvalid);
  res.mesh.points = std::move(run.points_out);
  res.mesh.tets = std::move(run.tets_out);
  for (const Tet& t : res.mesh.tets)
    for (index_t v : t)
      if (v >= res.mesh.points.size())
        throw InternalError("TetGen returned an out-of-range vertex", std::source_location::current());
  if (res.mesh.tets.empty()) throw GeometryError("TetGen produced no tetrahedra inside the border");
  orient_tets_positive(res.mesh);
  res.flat_tets = classify_tets(res.mesh).degenerate;
  res.unused_points = count_unreferenced_vertices(res.mesh);
  return res;
}

}  // namespace hexflow::kernels
