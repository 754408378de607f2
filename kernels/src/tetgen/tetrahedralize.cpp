#include "hexflow/kernels/tetgen/tetrahedralize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/engine/surface_shells.h"
#include "hexflow/engine/tet_adjacency.h"
#include "tetgen_adapter.h"

namespace hexflow::kernels {

namespace {
std::string number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
// Why TetGen's boundary would be refused by the next stage (the pipeline's input validation):
// not a closed manifold of non-degenerate triangles, or crossing or touching itself; empty if fine.
std::string boundary_problem(const TetMesh& mesh) {
  const BoundarySurface b = extract_boundary(mesh, build_tet_adjacency(mesh));
  const SurfaceCheck check = check_surface(b.surface);
  if (!check.is_closed_solid_boundary()) return check.first_problem();
  if (const SelfIntersections si = find_self_intersections(b.surface); si.count)
    return std::to_string(si.count) + " pairs of its boundary triangles cross or touch";
  return {};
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
  if (params.target_edge > 0) {
    result.target_edge = params.target_edge;
  } else {
    result.target_edge = average_edge_length(surface);
    if (params.max_default_edge > 0) result.target_edge = std::min(result.target_edge, params.max_default_edge);
  }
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
  auto switches = [&](double volume_bound, bool quality) {
    std::string sw = "p";
    if (quality) sw += "q" + number(params.radius_edge_ratio);
    sw += "a" + number(volume_bound);
    // TetGen's quality refinement can run away near small input angles: on the gear's surface
    // at size 0.0926 it kept inserting points for minutes (millions of them); at 0.0906 it
    // stopped after 67 k. Normal runs need about 1.25 points per regular tet of the volume
    // bound plus up to ~10 per surface vertex (grading away from a surface finer than the
    // target: gear at 0.15, 30.6 k); four times that bounds the work and leaves normal runs alone.
    if (quality) {
      // TetGen reads the number as an int.
      result.steiner_cap = std::min<std::size_t>(static_cast<std::size_t>(5 * estimate) + 40 * surface.points.size() + 1000,
                                                 std::numeric_limits<int>::max());
      sw += "S" + std::to_string(result.steiner_cap);
    } else {
      result.steiner_cap = 0;
    }
    if (!params.split_boundary) sw += "Y";
    return sw + "MQ";
  };
  // The quality refinement splits long input edges at their midpoints; rounded off the line, a
  // midpoint can leave a tet on the surface whose boundary face is its two neighbours on the edge
  // and itself: a valid TetGen mesh (its exact predicates see a sliver), but a boundary triangle
  // of zero area to every later stage, or boundary triangles that touch (a 24-gon cylinder with
  // fan caps, 92 triangles, at sizes 0.15-0.35). Another volume bound moves the midpoints;
  // without the quality switch no edge is split so. So the boundary is checked as the pipeline
  // will check it, and the run repeated where it fails.
  const bool quality = params.radius_edge_ratio > 0;
  const std::array<double, 3> bounds = {1.0, 0.9, 0.8};
  for (std::size_t attempt = 0;; ++attempt) {
    const bool last = !quality || attempt == bounds.size();
    const std::string sw = switches(regular * (last ? 1.0 : bounds[attempt]), quality && !last);
    detail::TetgenRun run = detail::run_tetgen_plc(surface.points, surface.tris, sw, shells.cavity_points);
    result.switches = sw;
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
    const std::string problem = boundary_problem(result.mesh);
    result.quality_dropped = quality && last;
    if (problem.empty()) break;
    if (last) throw GeometryError("TetGen's mesh of the surface has an invalid boundary even without quality refinement: " + problem);
  }
  if (result.mesh.tets.empty()) throw GeometryError("TetGen produced no tetrahedra");
  return result;
}

}  // namespace hexflow::kernels
