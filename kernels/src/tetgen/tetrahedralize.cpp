#include "hexflow/kernels/tetgen/tetrahedralize.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/surface_shells.h"
#include "tetgen_adapter.h"

namespace hexflow::kernels {

namespace {
std::string number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
}  // namespace

TetrahedralizeResult tetrahedralize_surface(const TriSurface& surface, const TetrahedralizeParams& params) {
  if (surface.tris.empty()) throw GeometryError("the surface has no triangles");
  if (const std::size_t v = first_out_of_range(surface.points); v < surface.points.size())
    throw GeometryError("vertex " + std::to_string(v) + " has a coordinate beyond +-1e100");

  const SurfaceCheck check = check_surface(surface);
  if (!check.is_closed_solid_boundary())
    throw GeometryError("the surface does not bound a solid: " + check.first_problem());
  if (!(check.signed_volume > 0))
    throw GeometryError("the surface encloses a non-positive volume (it is oriented inwards)");
  // TetGen can crash on self-intersecting input instead of reporting it: check first.
  const SelfIntersections si = find_self_intersections(surface);
  if (si.count)
    throw GeometryError("the surface intersects itself: " + std::to_string(si.count) +
                        " pairs of triangles (first: triangles " + std::to_string(si.examples[0].first) + " and " +
                        std::to_string(si.examples[0].second) + ")");

  // Cavities are carved out through TetGen's hole points (it would fill them otherwise); shells
  // that nest into no solid are refused.
  const SurfaceShells shells = analyze_shells(surface);
  if (!shells.problem.empty()) throw GeometryError(shells.problem);

  TetrahedralizeResult result;
  result.target_edge = params.target_edge > 0 ? params.target_edge : average_edge_length(surface);
  if (!std::isfinite(result.target_edge) || result.target_edge <= 0)
    throw GeometryError("cannot derive a positive target edge length from the surface");
  // Refuse sizes that would ask TetGen for more tets than 32-bit ids (or memory) allow.
  const double regular = std::pow(result.target_edge, 3) / (6.0 * std::sqrt(2.0));
  const double estimate = check.signed_volume / regular;
  if (!(estimate < 4e8))
    throw GeometryError("a target edge of " + number(result.target_edge) + " would make about " +
                        std::to_string(static_cast<long long>(std::min(estimate, 1e18))) +
                        " tets (more than 400 million): choose a larger size");

  // p: PLC input; q: radius-edge bound; a: volume bound of a regular tet of the target edge
  // (h^3 / (6 sqrt 2)); M: never merge nearly coplanar facets (that would move the boundary);
  // Y: no Steiner points on the surface; Q: quiet.
  std::string sw = "p";
  if (params.radius_edge_ratio > 0) sw += "q" + number(params.radius_edge_ratio);
  sw += "a" + number(regular);
  // TetGen's quality refinement can run away near small input angles: on the gear's surface at
  // size 0.0926 it kept inserting points for minutes (millions of them); at 0.0906 it stopped
  // after 67 k. Normal runs need about 1.25 points per regular tet of the volume bound plus up
  // to ~10 per surface vertex (grading away from a surface finer than the target: gear at 0.15,
  // 30.6 k); four times that bounds the work and leaves normal runs alone.
  if (params.radius_edge_ratio > 0) {
    // TetGen reads the number as an int.
    result.steiner_cap = std::min<std::size_t>(static_cast<std::size_t>(5 * estimate) + 40 * surface.points.size() + 1000,
                                               std::numeric_limits<int>::max());
    sw += "S" + std::to_string(result.steiner_cap);
  }
  if (!params.split_boundary) sw += "Y";
  sw += "MQ";
  result.switches = sw;

  detail::TetgenRun run = detail::run_tetgen_plc(surface.points, surface.tris, sw, shells.cavity_points);
  result.input_vertices = surface.points.size();
  result.steiner_points = run.points_out.size() > surface.points.size() ? run.points_out.size() - surface.points.size() : 0;
  result.mesh.points = std::move(run.points_out);
  result.mesh.tets = std::move(run.tets_out);
  for (const Tet& t : result.mesh.tets)
    for (index_t v : t)
      if (v >= result.mesh.points.size()) throw InternalError("TetGen returned an out-of-range vertex", std::source_location::current());
  orient_tets_positive(result.mesh);
  const TetOrientation o = classify_tets(result.mesh);
  if (o.degenerate) throw InternalError("TetGen returned " + std::to_string(o.degenerate) + " flat tets", std::source_location::current());
  if (result.mesh.tets.empty()) throw GeometryError("TetGen produced no tetrahedra");
  return result;
}

}  // namespace hexflow::kernels
