#include "hexflow/kernels/remesh/remesh.h"

#include "hexflow/engine/progress.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <cmath>
#include <numeric>
#include <cstdio>
#include <string>

#include "hexflow/engine/aabb_queries.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/surface_flips.h"
#include "../tetgen/tetgen_adapter.h"
#include "refinement_distances.h"
#include "restricted_delaunay.h"
#include "solid_classifier.h"
#include "spacing_grid.h"
#include "hexflow/engine/surface_samples.h"

namespace hexflow::kernels {

namespace {
using detail::RestrictedDelaunay;
using detail::SolidClassifier;

// Jitter of the seeds for the Delaunay combinatorics (x h): far above rounding noise, far below
// any distance that matters.
constexpr double kJitter = 1e-6;
// Refinement rounds in a row whose restricted Delaunay surface is empty before giving up.
constexpr int kMaxEmptyRounds = 8;

// Distance from every point to a triangle set, in parallel (each slot written by one task).
std::vector<double> distances(const std::vector<Vec3>& queries, const TriangleBvh& tree) {
  std::vector<double> d(queries.size());
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, queries.size(), kGrainQuery),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i)
                                d[i] = std::sqrt(tree.closest_point(queries[i]).sq_dist);
                            });
  return d;
}

// Max is exact and order-free, so a plain parallel reduction is deterministic.
double max_of(const std::vector<double>& v) {
  return oneapi::tbb::parallel_reduce(
      oneapi::tbb::blocked_range<std::size_t>(0, v.size(), kGrainCheap), 0.0,
      [&](const oneapi::tbb::blocked_range<std::size_t>& r, double m) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) m = std::max(m, v[i]);
        return m;
      },
      [](double a, double b) { return std::max(a, b); });
}

// The corners' part of dist1 (the border sampled at epsilon, against dT): the distance to dT
// of every seed a triangle uses; BorderToSurface measures the rest of the samples.
double corners_to_surface(const std::vector<Vec3>& seeds, const std::vector<Tri>& tris, const SolidClassifier& solid) {
  std::vector<std::uint8_t> used(seeds.size(), 0);
  for (const Tri& t : tris)
    for (index_t v : t) used[v] = 1;
  std::vector<Vec3> corners;
  for (std::size_t v = 0; v < seeds.size(); ++v)
    if (used[v]) corners.push_back(seeds[v]);
  return max_of(distances(corners, solid.tree()));
}

// Adds the wall time of f() to `seconds`.
template <class F>
decltype(auto) timed(double& seconds, F&& f) {
  const auto start = std::chrono::steady_clock::now();
  struct Add {
    double& s;
    std::chrono::steady_clock::time_point t0;
    ~Add() { s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
  } add{seconds, start};
  return f();
}

HausdorffDistances relative(double d1, double d2, double diagonal) {
  return {d1, d2, d1 / diagonal, d2 / diagonal};
}

// One repair point per manifold defect: the surface Delaunay ball centre of its restricted
// facet with the largest ball (the one farthest from every seed), then a spacing filter. With
// `every_facet`, the ball centres of all its facets are candidates (a defect that keeps coming
// back needs the spot sampled more densely than one point per round does).
std::vector<Vec3> repair_points(const RestrictedDelaunay& rdt, const std::vector<Vec3>& seeds,
                                const std::vector<detail::ManifoldDefect>& defects, const SolidClassifier& solid,
                                double min_radius, double spacing, bool every_facet) {
  struct Candidate {
    double radius;
    std::size_t order;
    Vec3 point;
  };
  std::vector<std::size_t> first(defects.size() + 1, 0);
  for (std::size_t d = 0; d < defects.size(); ++d) first[d + 1] = first[d] + (every_facet ? defects[d].tris.size() : 1);
  std::vector<Candidate> cand(first.back());
  oneapi::tbb::parallel_for(std::size_t{0}, defects.size(), [&](std::size_t d) {
    Candidate best{-1, first[d], Vec3::Zero()};
    for (std::size_t k = 0; k < defects[d].tris.size(); ++k) {
      const index_t t = defects[d].tris[k];
      const Vec3 x = detail::dual_crossing(rdt, t, solid);
      double r = std::numeric_limits<double>::infinity();
      for (index_t v : rdt.tris[t]) r = std::min(r, (x - seeds[v]).norm());
      if (every_facet)
        cand[first[d] + k] = {r, first[d] + k, x};
      else if (r > best.radius)
        best = {r, first[d], x};
    }
    if (!every_facet) cand[first[d]] = best;
  });
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
    return a.radius != b.radius ? a.radius > b.radius : a.order < b.order;
  });
  detail::SpacingGrid grid(spacing);
  std::vector<Vec3> out;
  for (const Candidate& c : cand) {
    if (!(c.radius > min_radius) || !grid.far_from_all(c.point)) continue;
    grid.insert(c.point);
    out.push_back(c.point);
  }
  return out;
}

// Where a manifold defect is, for the error message: the mean corner of its triangles.
Vec3 defect_centre(const RestrictedDelaunay& rdt, const std::vector<Vec3>& seeds, const detail::ManifoldDefect& d) {
  Vec3 c = Vec3::Zero();
  for (index_t t : d.tris)
    for (index_t v : rdt.tris[t]) c += seeds[v];
  return c / (3.0 * static_cast<double>(std::max<std::size_t>(d.tris.size(), 1)));
}

std::string format_point(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

std::string format_length(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

void validate_boundary(const TriSurface& boundary) {
  if (boundary.tris.empty()) throw GeometryError("the boundary surface has no triangles");
  if (const std::size_t v = first_out_of_range(boundary.points); v < boundary.points.size())
    throw GeometryError("boundary vertex " + std::to_string(v) + " has a coordinate that is not finite or beyond +-1e100");
  const SurfaceCheck check = check_surface(boundary);
  if (!check.is_closed_solid_boundary())
    throw GeometryError("the boundary does not bound a solid: " + check.first_problem());
  if (!(check.signed_volume > 0)) throw GeometryError("the boundary is oriented inwards (negative volume)");
}

void validate(const RemeshInput& in, const RemeshParams& p) {
  if (in.points.empty()) throw GeometryError("the point set is empty");
  if (!in.on_boundary.empty() && in.on_boundary.size() != in.points.size())
    throw GeometryError("on_boundary has " + std::to_string(in.on_boundary.size()) + " flags for " +
                        std::to_string(in.points.size()) + " points");
  if (const std::size_t v = first_out_of_range(in.points); v < in.points.size())
    throw GeometryError("point " + std::to_string(v) + " has a coordinate that is not finite or beyond +-1e100");
  if (in.support && &in.support->boundary() != &in.boundary)
    throw GeometryError("the remesh support was built for another boundary");
  if (!(p.epsilon > 0) || !(p.batch_spacing > 0) || !(p.repair_spacing > 0) || p.max_rounds < 1 ||
      p.max_repair_rounds < 0 || p.dense_repairs_after < 0)
    throw GeometryError("remesh parameters must be positive (epsilon, batch_spacing, repair_spacing, max_rounds)");
}
}  // namespace

RemeshSupport::RemeshSupport(const TriSurface& boundary) : boundary_(&boundary) {
  validate_boundary(boundary);
  solid_ = std::make_unique<SolidClassifier>(boundary);
}
RemeshSupport::~RemeshSupport() = default;
RemeshSupport::RemeshSupport(RemeshSupport&&) noexcept = default;
RemeshSupport& RemeshSupport::operator=(RemeshSupport&&) noexcept = default;

RemeshResult remesh_boundary(const RemeshInput& in, const RemeshParams& params) {
  validate(in, params);
  std::optional<RemeshSupport> own;
  if (!in.support) own.emplace(in.boundary);
  const RemeshSupport& support = in.support ? *in.support : *own;
  RemeshResult res;
  res.h = params.h > 0 ? params.h : average_edge_length(in.boundary);
  if (!(res.h > 0) || !std::isfinite(res.h)) throw GeometryError("cannot derive a positive h from the boundary");
  res.epsilon = params.epsilon * res.h;
  res.bbox_diagonal = bounding_box(in.boundary.points).diagonal();
  res.num_input_points = in.points.size();
  const SolidClassifier& solid = support.solid();

  // Seeds: the boundary points of P (given, or tagged by distance), in point order.
  res.on_boundary.assign(in.points.size(), 0);
  if (!in.on_boundary.empty()) {
    for (std::size_t i = 0; i < in.points.size(); ++i) res.on_boundary[i] = in.on_boundary[i] ? 1 : 0;
  } else {
    const double tol = params.boundary_tolerance * res.h;
    oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, in.points.size(), kGrainQuery),
                              [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                                for (std::size_t i = r.begin(); i != r.end(); ++i)
                                  res.on_boundary[i] = solid.distance(in.points[i]) <= tol ? 1 : 0;
                              });
  }
  // Exact duplicates would become two jittered seeds 1e-6 h apart: keep the first of each.
  {
    std::vector<index_t> ids;
    for (std::size_t i = 0; i < in.points.size(); ++i)
      if (res.on_boundary[i]) ids.push_back(static_cast<index_t>(i));
    auto lex = [&](index_t a, index_t b) {
      const Vec3 &p = in.points[a], &q = in.points[b];
      return p.x() != q.x() ? p.x() < q.x() : p.y() != q.y() ? p.y() < q.y() : p.z() != q.z() ? p.z() < q.z() : a < b;
    };
    oneapi::tbb::parallel_sort(ids.begin(), ids.end(), lex);
    for (std::size_t k = 1; k < ids.size(); ++k)
      if (in.points[ids[k]] == in.points[ids[k - 1]]) {
        // ids[k-1] has the smaller index among equal points (sorted by index last).
        res.on_boundary[ids[k]] = 0;
        ++res.duplicate_points;
      }
  }
  std::vector<Vec3> seeds;
  std::vector<index_t> seed_id;  // seed -> point id in border.points
  for (std::size_t i = 0; i < in.points.size(); ++i)
    if (res.on_boundary[i]) {
      seeds.push_back(in.points[i]);
      seed_id.push_back(static_cast<index_t>(i));
    }
  res.boundary_points = seeds.size();
  if (seeds.empty()) throw GeometryError("none of the points lies on the boundary: nothing to remesh it with");
  if (seeds.size() < 4)
    throw GeometryError("only " + std::to_string(seeds.size()) +
                        " points lie on the boundary (4 or more are needed): the size is about the part's own; give a smaller --size");
  if (!detail::points_span_3d(seeds))
    throw GeometryError("the boundary points are coplanar: they cannot span the boundary of a solid");

  res.border.points.assign(in.points.begin(), in.points.end());
  // Every seed, for the refinement's test "is a seed already on this sample?" (closer than
  // half the sample spacing). A far sample so close to a seed is far only because that seed
  // has no restricted facet (typically the sample itself, inserted in an earlier round, whose
  // Voronoi cell meets dT without crossing a Voronoi edge): a second seed on top of it cannot
  // help, and inserting it round after round stacked coincident seeds into zero-area
  // triangles. The next samples, epsilon away, split that cell instead.
  detail::SpacingGrid seed_grid(0.5 * res.epsilon);
  for (const Vec3& x : seeds) seed_grid.insert(x);
  auto add_seed = [&](const Vec3& x) {
    seed_grid.insert(x);
    seed_id.push_back(checked_index(res.border.points.size(), "remesh points"));
    seeds.push_back(x);
    res.border.points.push_back(x);
    res.on_boundary.push_back(1);
  };

  const std::vector<Vec3> samples = sample_triangles(in.boundary.points, in.boundary.tris, res.epsilon);
  res.samples = samples.size();
  const double batch = params.batch_spacing * res.h;
  int refine_rounds = 0, repair_rounds = 0, empty_rounds = 0;
  RestrictedDelaunay rdt;
  TriangleBvh border_tree;  // of rdt.tris, as the trackers last saw them
  detail::SampleToBorder to_border(samples);
  detail::BorderToSurface to_surface;
  bool converged = false;
  // Last resort, when every far sample lies within epsilon/20 of a seed: a seed whose restricted
  // Voronoi cell crosses no Voronoi edge on dT has no facet, and a second seed that close does
  // not change that (david at 5000 points). Four points of dT around the sample, epsilon/4 away
  // in the tangent plane of its input triangle, split that cell both ways; where all four are
  // on seeds already (inserted by earlier rounds), epsilon/2 then epsilon away.
  auto split_orphan_cells = [&](const auto& far, double spacing) {
    std::size_t n = 0;
    detail::SpacingGrid grid(spacing);
    for (const auto& f : far) {
      if (!grid.far_from_all(f.point)) continue;
      const ClosestPoint c = solid.tree().closest_point(f.point);
      if (c.tri == kInvalid) continue;
      const Tri& t = in.boundary.tris[c.tri];
      const Vec3& a = in.boundary.points[t[0]];
      const Vec3 normal = (in.boundary.points[t[1]] - a).cross(in.boundary.points[t[2]] - a).normalized();
      if (!normal.allFinite()) continue;
      const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
      bool any = false;
      for (const double step : {0.25, 0.5, 1.0}) {
        for (const Vec3& dir : {t1, Vec3(-t1), t2, Vec3(-t2)}) {
          const Vec3 q = solid.tree().closest_point(f.point + step * res.epsilon * dir).point;
          if (!seed_grid.far_from_all(q, 0.05 * res.epsilon)) continue;
          add_seed(q);
          ++n;
          any = true;
        }
        if (any) break;
      }
      if (any) grid.insert(f.point);
    }
    return n;
  };
  for (;;) {
    border_tree = TriangleBvh();  // the last round's: not held through this round's Delaunay
    rdt = timed(res.restricted_delaunay_seconds,
                [&] { return detail::restricted_delaunay(seeds, solid, kJitter * res.h); });
    ++res.rounds;
    res.delaunay_slabs = rdt.delaunay_slabs;
    res.delaunay_merged_points = rdt.delaunay_merged_points;
    res.delaunay_fallbacks += rdt.delaunay_fallback != nullptr;
    progress_tick();
    // No facet at all: every Voronoi vertex of the seeds lies on one side of dT, as when the
    // solid is far thinner than the seed spacing everywhere (a needle of width 1 at h = 3600:
    // 64 empty rounds of 540 k far samples took 35 s, then no volume). Seeds no closer than
    // epsilon / 2 cannot change that for long.
    empty_rounds = rdt.tris.empty() ? empty_rounds + 1 : 0;
    if (empty_rounds == kMaxEmptyRounds)
      throw GeometryError("the restricted Delaunay surface of the " + std::to_string(seeds.size()) +
                          " boundary points has no facet after " + std::to_string(kMaxEmptyRounds) +
                          " rounds: the solid is much thinner than the point spacing (h = " + format_length(res.h) +
                          ") everywhere; mesh it with a smaller --size");
    // A non-manifold spot is repaired before anything else: the surface must be valid.
    const std::vector<detail::ManifoldDefect> defects = detail::find_manifold_defects(rdt.tris, seeds.size());
    if (res.rounds == 1 || defects.empty())
      timed(res.distance_seconds, [&] {
        border_tree = TriangleBvh(seeds, rdt.tris);
        to_border.update(rdt.tris, border_tree, res.epsilon);
        to_surface.update(seeds, rdt.tris, solid.tree(), res.epsilon);
      });
    if (res.rounds == 1) {
      res.initial_triangles = rdt.tris.size();
      // The first update measured every sample both ways: exact.
      res.before = timed(res.distance_seconds, [&] {
        return relative(std::max(to_surface.max(), corners_to_surface(seeds, rdt.tris, solid)), to_border.max(),
                        res.bbox_diagonal);
      });
    }
    if (!defects.empty()) {
      if (repair_rounds == params.max_repair_rounds)
        throw GeometryError("the restricted Delaunay surface is still not manifold after " +
                            std::to_string(repair_rounds) + " repair rounds (" + std::to_string(defects.size()) +
                            " non-manifold edges or vertices, the first near " + format_point(defect_centre(rdt, seeds, defects[0])) +
                            "; the boundary points are too sparse near thin parts or sharp features)");
      // Defects still there after dense_repairs_after rounds sit on features thinner than the
      // spacing (a folded sliver of a coarse CAD surface: one point per round chased the
      // defect along it for 128 rounds): every facet's point, a quarter of the spacing apart.
      const bool escalate = repair_rounds >= params.dense_repairs_after;
      const std::vector<Vec3> pts = repair_points(rdt, seeds, defects, solid, 1e-3 * res.h,
                                                  (escalate ? 0.25 : 1.0) * params.repair_spacing * res.h, escalate);
      if (pts.empty())
        throw GeometryError("the restricted Delaunay surface has " + std::to_string(defects.size()) +
                            " non-manifold edges or vertices that no point insertion can repair");
      for (const Vec3& x : pts) add_seed(x);
      res.repair_points += pts.size();
      res.repaired_defects += defects.size();
      ++repair_rounds;
      res.repair_rounds = static_cast<std::size_t>(repair_rounds);
      continue;
    }
    if (to_border.max() <= res.epsilon && to_surface.max() <= res.epsilon) {
      converged = true;
      break;
    }
    if (refine_rounds == params.max_rounds) break;
    // Algorithm 1, both ways: the samples of dT farthest from the border, and the points of dT
    // nearest to the border samples farthest from dT (where a border triangle cuts a curved
    // or sharp part of dT short), farthest first, at least epsilon' apart within a batch.
    struct Far {
      double dist;
      std::size_t order;
      Vec3 point;
    };
    std::vector<Far> far;
    const std::vector<double>& d = to_border.bound();
    for (std::size_t i = 0; i < d.size(); ++i)
      if (d[i] > res.epsilon) far.push_back({d[i], i, samples[i]});
    for (std::size_t i = 0; i < to_surface.far().size(); ++i)
      far.push_back({to_surface.far()[i].dist, d.size() + i, to_surface.far()[i].foot});
    oneapi::tbb::parallel_sort(far.begin(), far.end(), [](const Far& a, const Far& b) {
      return a.dist != b.dist ? a.dist > b.dist : a.order < b.order;
    });
    // When every far sample lies on a seed (half the sample spacing), the seeds there have no
    // restricted facet; a seed a tenth of that away splits their Voronoi cell (a short edge in
    // a few spots, against a border that never gets within epsilon there).
    std::size_t added = 0;
    for (const double radius : {0.5 * res.epsilon, 0.05 * res.epsilon}) {
      detail::SpacingGrid grid(batch);
      for (const Far& f : far) {
        if (!grid.far_from_all(f.point) || !seed_grid.far_from_all(f.point, radius)) continue;
        grid.insert(f.point);
        add_seed(f.point);
        ++added;
      }
      if (added > 0) break;
    }
    if (added == 0) added = split_orphan_cells(far, batch);
    res.refinement_points += added;
    ++refine_rounds;
    if (added == 0) break;  // every far sample sits on a seed already: more rounds change nothing
  }

  // Final border over point ids, checked: never hand back a surface TetGen would refuse.
  res.degenerate_flips = flip_degenerate_triangles(seeds, rdt.tris);
  if (res.degenerate_flips > 0)  // the trackers follow the flipped triangles (only those are new)
    timed(res.distance_seconds, [&] {
      border_tree = TriangleBvh(seeds, rdt.tris);
      to_border.update(rdt.tris, border_tree, res.epsilon);
      to_surface.update(seeds, rdt.tris, solid.tree(), res.epsilon);
    });
  res.border.tris.resize(rdt.tris.size());
  std::vector<std::uint8_t> used(seeds.size(), 0);
  for (std::size_t t = 0; t < rdt.tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      res.border.tris[t][k] = seed_id[rdt.tris[t][k]];
      used[rdt.tris[t][k]] = 1;
    }
  res.unused_seeds = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  res.triangles = res.border.tris.size();
  // Exact distances of the final border: BorderToSurface's are exact, and of SampleToBorder's
  // upper bounds only those that could exceed the exact ones are measured again.
  res.after = timed(res.distance_seconds, [&] {
    return relative(std::max(to_surface.max(), corners_to_surface(seeds, rdt.tris, solid)),
                    to_border.exact_max(rdt.tris, border_tree), res.bbox_diagonal);
  });
  res.converged = converged && res.after.dist1 <= res.epsilon && res.after.dist2 <= res.epsilon;
  const SurfaceCheck check = check_surface(res.border);
  if (!check.is_closed_solid_boundary())
    throw GeometryError("the remeshed boundary is not a valid solid boundary: " + check.first_problem());
  if (!(check.signed_volume > 0)) throw GeometryError("the remeshed boundary encloses no volume");
  const SelfIntersections si = find_self_intersections(res.border);
  if (si.count)
    throw GeometryError("the remeshed boundary intersects itself (" + std::to_string(si.count) +
                        " triangle pairs): parts of the solid thinner than the size, or closer to each other than it? give a smaller --size");
  return res;
}

}  // namespace hexflow::kernels
