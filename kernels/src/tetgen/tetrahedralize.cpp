#include "hexflow/kernels/tetgen/tetrahedralize.h"

#include <algorithm>
#include <vector>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/engine/surface_shells.h"
#include "hexflow/engine/surface_split.h"
#include "hexflow/engine/tet_adjacency.h"
#include "tetgen_adapter.h"

namespace hexflow::kernels {

namespace {
std::string short_number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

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

  // Shells meeting at a corner or an edge through vertices of their own pass the checks above,
  // and TetGen would merge the vertices: the solid is not a manifold there.
  if (const auto [a, b] = first_coincident_vertices(surface); a != kInvalid) {
    const Vec3& p = surface.points[a];
    throw GeometryError("vertices " + std::to_string(a) + " and " + std::to_string(b) + " lie at the same point (" +
                        short_number(p.x()) + ", " + short_number(p.y()) + ", " + short_number(p.z()) +
                        "): the solid touches itself there (parts meeting at a corner or an edge); weld them or move the parts apart");
  }

  // Cavities are carved out through TetGen's hole points (it would fill them otherwise); shells
  // that nest into no solid are refused.
  const SurfaceShells shells = analyze_shells(surface);
  if (!shells.problem.empty()) throw GeometryError(shells.problem);

  TetrahedralizeResult result;
  const double average = average_edge_length(surface);
  double uncapped = 0;  // the default before its cap (0: an explicit target)
  if (params.target_edge > 0) {
    result.target_edge = params.target_edge;
  } else {
    uncapped = average;
    result.target_edge = params.max_default_edge > 0 ? std::min(uncapped, params.max_default_edge) : uncapped;
  }
  if (!std::isfinite(result.target_edge) || result.target_edge <= 0)
    throw GeometryError("cannot derive a positive target edge length from the surface");
  // Refuse sizes that would ask TetGen for more tets than 32-bit ids (or memory) allow.
  const double regular = std::pow(result.target_edge, 3) / (6.0 * std::sqrt(2.0));
  const double estimate = check.signed_volume / regular;
  if (!(estimate < 4e8))
    throw GeometryError("a target edge of " + short_number(result.target_edge) + " would make about " +
                        std::to_string(static_cast<long long>(std::min(estimate, 1e18))) +
                        " tets (more than 400 million): choose a larger size");
  if (params.max_tets > 0 && !(estimate <= params.max_tets))
    throw ResourceError("a target edge of " + short_number(result.target_edge) + " would make about " +
                        std::to_string(static_cast<long long>(estimate)) + " tets, more than the budget of " +
                        std::to_string(static_cast<long long>(params.max_tets)));

  // TetGen splits long input edges at rounded midpoints off the line, which left zero-area or
  // touching boundary triangles (a 24-gon cylinder with fan caps, 92 triangles, at sizes
  // 0.15-0.35, and scaled by 1e4): where its mesh is refused, the input split down to the target
  // (split_long_edges, the same solid) is given to it to keep as it is (Y).
  const double target = result.target_edge;  // result.target_edge becomes the kept run's
  std::optional<TriSurface> split;
  bool split_tried = false;
  auto split_surface = [&]() -> const TriSurface* {
    if (!split_tried) {
      split_tried = true;
      const double regular_tets = check.signed_volume / regular;
      // Split edges end at 0.65-1.3 x the target, about the target on average: at 1 x (0.5-1) TetGen
      // graded the tets near the finer boundary (the shared cylinder: 100 k tets against 54 k).
      // Its triangles: ~4.6 per target^2 of area, ~3 per h^2 at 1.3 x; twice that bounds the work.
      const double triangles = 10 * check.area / (target * target) + 2 * regular_tets + 1e5;
      split = split_long_edges(surface, 1.3 * target, static_cast<std::size_t>(std::min(triangles, 4e8)));
      if (split && split->tris.size() == surface.tris.size()) split.reset();  // no edge was long
      // Rounded midpoints could in principle fold a triangle onto a neighbour: checked as the input was.
      if (split && (!check_surface(*split).is_closed_solid_boundary() || find_self_intersections(*split).count))
        split.reset();
    }
    return split ? &*split : nullptr;
  };

  // p: PLC input; q: radius-edge bound; a: volume bound of a regular tet of the target edge
  // (h^3 / (6 sqrt 2)); M: never merge nearly coplanar facets (that would move the boundary);
  // Y: no Steiner points on the surface; Q: quiet.
  struct Attempt {
    const TriSurface* input;
    double edge;        // the target edge
    double bound;       // x the volume of its regular tet
    bool quality;       // the radius-edge refinement
    bool keep_surface;  // Y
  };
  auto switches = [&](const Attempt& at) {
    std::string sw = "p";
    if (at.quality) sw += "q" + number(params.radius_edge_ratio);
    const double volume_bound = std::pow(at.edge, 3) / (6.0 * std::sqrt(2.0)) * at.bound;
    sw += "a" + number(volume_bound);
    // TetGen's quality refinement can run away near small input angles: on the gear's surface
    // at size 0.0926 it kept inserting points for minutes (millions of them); at 0.0906 it
    // stopped after 67 k. Normal runs need about 1.25 points per regular tet of the volume
    // bound plus up to ~10 per surface vertex (grading away from a surface finer than the
    // target: gear at 0.15, 30.6 k); four times that bounds the work and leaves normal runs alone.
    result.steiner_cap = 0;
    if (at.quality) {
      // TetGen reads the number as an int.
      result.steiner_cap = std::min<std::size_t>(static_cast<std::size_t>(5 * check.signed_volume / volume_bound) + 40 * at.input->points.size() + 1000,
                                                 std::numeric_limits<int>::max());
      sw += "S" + std::to_string(result.steiner_cap);
    }
    if (at.keep_surface) sw += "Y";
    return sw + "MQ";
  };
  // TetGen's boundary is checked as the pipeline will check it and the run repeated where it
  // fails: with the quality switch on the input; then on the input split down to the target with
  // the split kept as it is (Y: TetGen adds no point on it); the quality switch on the input at
  // 0.9 and 0.8 of the bound (other bounds change which edges it splits); without the quality
  // switch at 1 and 0.9; the split kept without it. Where the input had no edge to split, a
  // capped default tries the surface's average edge (what the cap replaced). At last the input's
  // triangles are kept (Y: valid, the input passed these checks, but long triangles then stay
  // unrefined and so do the tets at them).
  const bool quality = params.radius_edge_ratio > 0;
  std::vector<Attempt> attempts;
  attempts.reserve(16);  // the longest chain has 11 (and GCC 12 warns wrongly on its growth)
  // A surface much coarser than the target (a CAD export, a --size far below its edges) starts
  // on its split: TetGen refining its long edges itself can also run away (a needle 1.5e6 long
  // at a target of 11: minutes in its segment repair, past its Steiner cap).
  const bool coarse = params.split_boundary && average > 1.5 * target && split_surface();
  if (coarse) attempts.push_back({split_surface(), target, 1.0, quality, true});
  else if (quality) attempts.push_back({&surface, target, 1.0, true, !params.split_boundary});
  const std::size_t first_runs = attempts.size();  // then the rest, the split surface asked for
  bool chain_built = false;
  std::string first_problem;
  for (std::size_t k = 0;; ++k) {
    if (k == first_runs) {
      // The rest of the chain, built only once the first run failed (the split costs time).
      chain_built = true;
      const TriSurface* split_input = params.split_boundary ? split_surface() : nullptr;
      if (quality && split_input && !coarse) attempts.push_back({split_input, target, 1.0, true, true});
      if (quality)
        for (double b : {0.9, 0.8}) attempts.push_back({&surface, target, b, true, !params.split_boundary});
      if (params.split_boundary) {
        for (double b : {1.0, 0.9}) attempts.push_back({&surface, target, b, false, false});
        if (split_input) {
          if (quality || !coarse) attempts.push_back({split_input, target, 1.0, false, true});  // else the first
        } else if (uncapped > target) {
          if (quality)
            for (double b : {1.0, 0.9, 0.8}) attempts.push_back({&surface, uncapped, b, true, false});
          for (double b : {1.0, 0.9}) attempts.push_back({&surface, uncapped, b, false, false});
        }
      }
      attempts.push_back({&surface, target, 1.0, false, true});
    }
    const Attempt at = attempts[k];
    const std::string sw = switches(at);
    detail::TetgenRun run = detail::run_tetgen_plc(at.input->points, at.input->tris, sw, shells.cavity_points);
    result.switches = sw;
    result.split_surface = at.input != &surface;
    result.target_edge = at.edge * std::cbrt(at.bound);  // the edge of the volume bound used
    result.quality_dropped = quality && !at.quality;
    result.input_vertices = surface.points.size();
    result.steiner_points = run.points_out.size() > surface.points.size() ? run.points_out.size() - surface.points.size() : 0;
    result.mesh.points = std::move(run.points_out);
    result.mesh.tets = std::move(run.tets_out);
    for (const Tet& t : result.mesh.tets)
      for (index_t v : t)
        if (v >= result.mesh.points.size()) throw InternalError("TetGen returned an out-of-range vertex", std::source_location::current());
    if (result.mesh.tets.empty()) throw GeometryError("TetGen produced no tetrahedra");
    orient_tets_positive(result.mesh);
    const TetOrientation o = classify_tets(result.mesh);
    if (o.degenerate) throw InternalError("TetGen returned " + std::to_string(o.degenerate) + " flat tets", std::source_location::current());
    const std::string problem = boundary_problem(result.mesh);
    if (problem.empty()) break;
    if (first_problem.empty()) first_problem = problem;
    result.retry_reason = first_problem;
    if (chain_built && k + 1 == attempts.size())
      throw GeometryError("TetGen's mesh of the surface has an invalid boundary even with the input's triangles kept: " + problem);
  }
  return result;
}

}  // namespace hexflow::kernels
