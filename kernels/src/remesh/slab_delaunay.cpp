#include "slab_delaunay.h"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <optional>

#include "../tetgen/tetgen_adapter.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::kernels::detail {

namespace {
constexpr std::size_t kLeaf = 16;
constexpr std::size_t kPointsPerSlab = 8192;
constexpr std::size_t kMaxSlabs = 16;
// Margins of the floating-point conflict tests, far above their rounding errors (~1e-15 of
// the same terms): inside the margin a point counts as a conflict, which is always safe.
constexpr double kMargin = 1e-13;

// A kd-tree over some of the points, for "may a point of this set lie in that region" queries.
class PointTree {
 public:
  PointTree(const std::vector<Vec3>& points, std::vector<index_t> ids) : points_(&points), ids_(std::move(ids)) {
    if (!ids_.empty()) build(0, ids_.size());
  }

  /// Whether hit(p) holds for some point p, visiting only nodes whose box passes may_hit(box).
  template <class MayHit, class Hit>
  bool any(MayHit&& may_hit, Hit&& hit) const {
    if (nodes_.empty()) return false;
    std::uint32_t stack[96];
    int top = 0;
    stack[top++] = 0;
    while (top) {
      const Node& n = nodes_[stack[--top]];
      if (!may_hit(n.box)) continue;
      if (n.left == 0) {
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k)
          if (hit((*points_)[ids_[k]])) return true;
      } else {
        stack[top++] = n.left;
        stack[top++] = n.left + 1;
      }
    }
    return false;
  }

 private:
  struct Node {
    BoundingBox box;
    std::uint32_t first = 0, count = 0;
    std::uint32_t left = 0;  ///< first of the two children (side by side); 0 for a leaf
  };

  void build(std::size_t root_first, std::size_t root_end) {
    struct Job {
      std::uint32_t node;
      std::size_t first, end;
    };
    nodes_.push_back({});
    std::vector<Job> jobs{{0, root_first, root_end}};
    while (!jobs.empty()) {
      const Job j = jobs.back();
      jobs.pop_back();
      BoundingBox box;
      for (std::size_t k = j.first; k < j.end; ++k) box.extend((*points_)[ids_[k]]);
      nodes_[j.node].box = box;
      nodes_[j.node].first = static_cast<std::uint32_t>(j.first);
      nodes_[j.node].count = static_cast<std::uint32_t>(j.end - j.first);
      if (j.end - j.first <= kLeaf) continue;
      Eigen::Index axis;
      box.extent().maxCoeff(&axis);
      const std::size_t mid = (j.first + j.end) / 2;
      const auto at = [&](std::size_t k) { return ids_.begin() + static_cast<std::ptrdiff_t>(k); };
      std::nth_element(at(j.first), at(mid), at(j.end), [&](index_t a, index_t b) {
        const double pa = (*points_)[a][axis], pb = (*points_)[b][axis];
        return pa != pb ? pa < pb : a < b;
      });
      const auto left = static_cast<std::uint32_t>(nodes_.size());
      nodes_[j.node].left = left;
      nodes_.push_back({});
      nodes_.push_back({});
      jobs.push_back({left, j.first, mid});
      jobs.push_back({left + 1, mid, j.end});
    }
  }

  const std::vector<Vec3>* points_;
  std::vector<index_t> ids_;
  std::vector<Node> nodes_;
};

// Whether some point of the trees may lie strictly inside the circumsphere of the positively
// oriented tet (a, b, c, d). With q = p - a: inside <=> F(q) = D |q|^2 - N . q < 0, where
// D = det(u, v, w) > 0 and N = |u|^2 v x w + |v|^2 w x u + |w|^2 u x v (no division: a flat
// tet's sphere is a near-plane and still decided). Over a box, F's minimum is separable.
bool sphere_conflict(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const std::vector<const PointTree*>& trees) {
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double D = u.dot(v.cross(w));
  const Vec3 N = u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v);
  const double L = std::max({u.norm(), v.norm(), w.norm()});
  // Error of F(q) for |q| <= Q: D's and N's own (L^3, L^4 terms) and the evaluation's.
  const double eD = kMargin * (L * L * L + std::abs(D)), eN = kMargin * (L * L * L * L + N.norm());
  auto may_hit = [&](const BoundingBox& box) {
    double lo = 0, q2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double l = box.min[i] - a[i], h = box.max[i] - a[i];
      auto g = [&](double x) { return D * x * x - N[i] * x; };
      double m = std::min(g(l), g(h));
      if (D > 0) m = std::min(m, g(std::clamp(N[i] / (2 * D), l, h)));
      lo += m;
      q2 += std::max(l * l, h * h);
    }
    return lo < eD * q2 + eN * std::sqrt(q2);
  };
  auto hit = [&](const Vec3& p) {
    const Vec3 q = p - a;
    const double q2 = q.squaredNorm();
    return D * q2 - N.dot(q) < eD * q2 + eN * std::sqrt(q2);
  };
  for (const PointTree* t : trees)
    if (t->any(may_hit, hit)) return true;
  return false;
}

// Whether some point of the trees may lie beyond the plane of facet (x, y, z), on the side
// away from o (the tet's fourth vertex).
bool halfspace_conflict(const Vec3& x, const Vec3& y, const Vec3& z, const Vec3& o, const std::vector<const PointTree*>& trees) {
  Vec3 n = (y - x).cross(z - x);
  const double side = n.dot(o - x);
  const double L = std::max({(y - x).norm(), (z - x).norm(), (o - x).norm()});
  const double e = kMargin * (L * L + n.norm());
  if (!(std::abs(side) > e * L)) return true;  // a flat tet: no side to trust
  if (side > 0) n = -n;  // outward
  auto may_hit = [&](const BoundingBox& box) {
    double hi = 0, q2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double l = box.min[i] - x[i], h = box.max[i] - x[i];
      hi += std::max(n[i] * l, n[i] * h);
      q2 += std::max(l * l, h * h);
    }
    return hi > -e * std::sqrt(q2);
  };
  auto hit = [&](const Vec3& p) {
    const Vec3 q = p - x;
    return n.dot(q) > -e * q.norm();
  };
  for (const PointTree* t : trees)
    if (t->any(may_hit, hit)) return true;
  return false;
}

// Parity of the permutation that sorts (a, b, c), and the sorted triple.
std::pair<std::array<index_t, 3>, std::uint8_t> sorted_facet(index_t a, index_t b, index_t c) {
  const std::uint8_t inversions = static_cast<std::uint8_t>((a > b) + (a > c) + (b > c));
  std::array<index_t, 3> s{a, b, c};
  std::sort(s.begin(), s.end());
  return {s, static_cast<std::uint8_t>(inversions & 1)};
}

SlabDelaunay one_run(const std::vector<Vec3>& points, const char* fallback, std::size_t slabs = 1,
                     std::size_t merged = 0) {
  SlabDelaunay out;
  out.slabs = slabs;
  out.merged_points = merged;
  TetMesh mesh{points, run_tetgen_delaunay(points)};
  orient_tets_positive(mesh);
  out.adjacency = build_tet_adjacency(mesh);
  out.tets = std::move(mesh.tets);
  out.fallback = fallback;
  return out;
}

// The checks every Delaunay tetrahedralization of points in general position passes: glued
// facets in pairs, every point a vertex, and the boundary (the hull) one triangulated sphere.
const char* check_delaunay(const SlabDelaunay& d, std::size_t n) {
  if (d.adjacency.num_nonmanifold_facets) return "the merged tets overlap (non-manifold facets)";
  std::vector<std::uint8_t> used(n, 0), on_border(n, 0);
  for (std::size_t t = 0; t < d.tets.size(); ++t)
    for (unsigned lf = 0; lf < 4; ++lf) {
      used[d.tets[t][lf]] = 1;
      if (d.adjacency.is_border(facet_of(static_cast<TetId>(t), lf)))
        for (std::uint8_t k : kTetFacetVerts[lf]) on_border[d.tets[t][k]] = 1;
    }
  const auto vb = static_cast<std::size_t>(std::count(on_border.begin(), on_border.end(), 1));
  if (std::count(used.begin(), used.end(), 1) != static_cast<std::ptrdiff_t>(n)) return "a point is in no merged tet";
  if (vb < 4 || d.adjacency.num_border_facets != 2 * vb - 4) return "the merged tets' boundary is not one sphere";
  return nullptr;
}
}  // namespace

std::size_t delaunay_slabs(std::size_t n) {
  if (!tetgen_runs_concurrently()) return 1;  // one after the other, slabs only cost
  const std::size_t threads =
      std::min(static_cast<std::size_t>(oneapi::tbb::this_task_arena::max_concurrency()),
               oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism));
  return std::clamp<std::size_t>(std::min(threads, n / kPointsPerSlab), 1, kMaxSlabs);
}

SlabDelaunay slab_delaunay(const std::vector<Vec3>& points, std::size_t slabs, std::size_t shared) {
  HEXFLOW_ASSERT(shared <= points.size());
  const std::size_t n = points.size() - shared;  // the points cut into slabs
  if (slabs < 2 || n < 64 * slabs) return one_run(points, nullptr);

  // Slabs of equal count along the longest axis, ties by index; the shared points join each.
  Eigen::Index axis;
  bounding_box(std::span(points).first(n)).extent().maxCoeff(&axis);
  std::vector<index_t> order(n);
  std::iota(order.begin(), order.end(), index_t{0});
  oneapi::tbb::parallel_sort(order.begin(), order.end(), [&](index_t a, index_t b) {
    return points[a][axis] != points[b][axis] ? points[a][axis] < points[b][axis] : a < b;
  });
  std::vector<std::vector<index_t>> ids(slabs);
  std::vector<std::vector<Vec3>> local(slabs);
  std::vector<PointTree> trees;
  for (std::size_t s = 0; s < slabs; ++s) {
    const auto b = order.begin() + static_cast<std::ptrdiff_t>(s * n / slabs);
    const auto e = order.begin() + static_cast<std::ptrdiff_t>((s + 1) * n / slabs);
    ids[s].assign(b, e);
  }
  std::vector<std::optional<PointTree>> built(slabs);
  oneapi::tbb::parallel_for(std::size_t{0}, slabs, std::size_t{1}, [&](std::size_t s) { built[s].emplace(points, ids[s]); });
  trees.reserve(slabs);
  for (auto& t : built) trees.push_back(std::move(*t));
  for (std::size_t s = 0; s < slabs; ++s)
    for (std::size_t k = n; k < n + shared; ++k) ids[s].push_back(static_cast<index_t>(k));
  oneapi::tbb::parallel_for(std::size_t{0}, slabs, std::size_t{1}, [&](std::size_t s) {
    local[s].resize(ids[s].size());
    for (std::size_t k = 0; k < ids[s].size(); ++k) local[s][k] = points[ids[s][k]];
  });
  std::vector<std::optional<std::vector<Tet>>> runs = run_tetgen_delaunays(local);
  for (const auto& r : runs)
    if (!r) return one_run(points, "a slab's TetGen run failed", slabs);

  // Each slab's tets, over global ids and oriented; the proven ones kept, the vertices of the
  // others (and of hull facets with a point beyond them) marked as U.
  std::vector<std::uint8_t> in_u(n + shared, 0);
  std::fill(in_u.begin() + static_cast<std::ptrdiff_t>(n), in_u.end(), 1);  // in every run
  std::vector<std::vector<Tet>> proven(slabs);
  oneapi::tbb::parallel_for(std::size_t{0}, slabs, std::size_t{1}, [&](std::size_t s) {
    TetMesh mesh{std::move(local[s]), std::move(*runs[s])};
    // Hull facets matter only for points on a slab's hull; shared points enclosing the rest
    // leave none there (every other point's Voronoi cell is bounded).
    const TetAdjacency adj = shared ? TetAdjacency{} : build_tet_adjacency(mesh);
    std::vector<const PointTree*> others;
    for (std::size_t o = 0; o < slabs; ++o)
      if (o != s) others.push_back(&trees[o]);
    std::vector<std::uint8_t> ok(mesh.tets.size());
    std::vector<Tet> oriented(mesh.tets.size());  // vertices by global id, then positively oriented
    oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, mesh.tets.size(), kGrainQuery),
                              [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
      for (std::size_t t = r.begin(); t != r.end(); ++t) {
        const auto& p = mesh.points;
        // The tests' rounding depends on the vertex order, which depends on TetGen's insertion
        // order (shuffled by rand(), shared by overlapping runs): by global id, then oriented.
        Tet c = mesh.tets[t];
        std::sort(c.begin(), c.end(), [&](index_t x, index_t y) { return ids[s][x] < ids[s][y]; });
        if (orient3d(p[c[0]], p[c[1]], p[c[2]], p[c[3]]) < 0) std::swap(c[2], c[3]);
        // A tet of shared points alone is in every slab's run: left to U's.
        const bool only_shared = std::all_of(c.begin(), c.end(), [&](index_t v) { return ids[s][v] >= n; });
        bool conflict = adj.num_nonmanifold_facets > 0 || only_shared ||
                        sphere_conflict(p[c[0]], p[c[1]], p[c[2]], p[c[3]], others);
        for (unsigned lf = 0; lf < 4 && !conflict && !shared; ++lf) {
          if (!adj.is_border(facet_of(static_cast<TetId>(t), lf))) continue;
          const Tet& o = mesh.tets[t];  // the adjacency's numbering
          std::array<index_t, 3> f{o[kTetFacetVerts[lf][0]], o[kTetFacetVerts[lf][1]], o[kTetFacetVerts[lf][2]]};
          std::sort(f.begin(), f.end(), [&](index_t x, index_t y) { return ids[s][x] < ids[s][y]; });
          conflict = halfspace_conflict(p[f[0]], p[f[1]], p[f[2]], p[o[lf]], others);
        }
        ok[t] = !conflict;
        oriented[t] = c;
        if (conflict)
          for (index_t v : c) std::atomic_ref<std::uint8_t>(in_u[ids[s][v]]).store(1, std::memory_order_relaxed);
      }
    });
    for (std::size_t t = 0; t < mesh.tets.size(); ++t)
      if (ok[t]) {
        Tet g;
        for (int k = 0; k < 4; ++k) g[k] = ids[s][oriented[t][k]];
        proven[s].push_back(g);
      }
  });

  std::vector<index_t> u;
  for (std::size_t i = 0; i < n + shared; ++i)
    if (in_u[i]) u.push_back(static_cast<index_t>(i));
  SlabDelaunay out;
  out.slabs = slabs;
  out.merged_points = u.size() - shared;
  if (2 * out.merged_points > n) return one_run(points, "more than half the points in conflict", slabs, out.merged_points);

  // The tets over U, and the region the proven tets leave open.
  std::vector<Tet> merged;
  if (u.size() >= 4) {
    TetMesh um;
    um.points.resize(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) um.points[k] = points[u[k]];
    try {
      um.tets = run_tetgen_delaunay(um.points);
    } catch (const Error&) {
      return one_run(points, "the run of the conflicting points failed", slabs, out.merged_points);
    }
    orient_tets_positive(um);
    const TetAdjacency uadj = build_tet_adjacency(um);
    // Facets over U of the proven tets and all facets of U's tets, sorted by vertex triple.
    struct Rec {
      std::array<index_t, 3> v;
      std::uint8_t from_u, parity, lf;
      index_t tet;
    };
    std::vector<Rec> recs;
    for (std::size_t s = 0; s < slabs; ++s)
      for (const Tet& c : proven[s])
        for (unsigned lf = 0; lf < 4; ++lf) {
          const auto& f = kTetFacetVerts[lf];
          if (!in_u[c[f[0]]] || !in_u[c[f[1]]] || !in_u[c[f[2]]]) continue;
          const auto [v, parity] = sorted_facet(c[f[0]], c[f[1]], c[f[2]]);
          recs.push_back({v, 0, parity, 0, 0});
        }
    for (std::size_t t = 0; t < um.tets.size(); ++t)
      for (unsigned lf = 0; lf < 4; ++lf) {
        const auto& f = kTetFacetVerts[lf];
        const Tet& c = um.tets[t];
        const auto [v, parity] = sorted_facet(u[c[f[0]]], u[c[f[1]]], u[c[f[2]]]);
        recs.push_back({v, 1, parity, static_cast<std::uint8_t>(lf), static_cast<index_t>(t)});
      }
    oneapi::tbb::parallel_sort(recs.begin(), recs.end(), [](const Rec& x, const Rec& y) {
      if (x.v != y.v) return x.v < y.v;
      if (x.from_u != y.from_u) return x.from_u < y.from_u;
      if (x.tet != y.tet) return x.tet < y.tet;
      return x.lf < y.lf;
    });
    std::vector<std::uint8_t> blocked(4 * um.tets.size(), 0), open(um.tets.size(), 0);
    std::vector<index_t> stack;
    for (std::size_t i = 0; i < recs.size();) {
      std::size_t j = i, proven_count = 0;
      std::uint8_t proven_parity = 0;
      for (; j < recs.size() && recs[j].v == recs[i].v; ++j)
        if (!recs[j].from_u) ++proven_count, proven_parity = recs[j].parity;
      if (proven_count > 0)
        for (std::size_t k = i; k < j; ++k) {
          if (!recs[k].from_u) continue;
          blocked[facet_of(recs[k].tet, recs[k].lf)] = 1;
          // U's tet across an open facet of a proven tet: in the open region.
          if (proven_count == 1 && recs[k].parity != proven_parity && !open[recs[k].tet]) {
            open[recs[k].tet] = 1;
            stack.push_back(recs[k].tet);
          }
        }
      i = j;
    }
    const bool any_proven = std::any_of(proven.begin(), proven.end(), [](const auto& p) { return !p.empty(); });
    if (!any_proven) std::fill(open.begin(), open.end(), 1);
    while (!stack.empty()) {
      const index_t t = stack.back();
      stack.pop_back();
      for (unsigned lf = 0; lf < 4; ++lf) {
        const FacetId g = uadj.opposite[facet_of(t, lf)];
        if (blocked[facet_of(t, lf)] || g == kBorder || g == kNonManifold) continue;
        const index_t o = tet_of(g);
        if (open[o]) continue;
        open[o] = 1;
        stack.push_back(o);
      }
    }
    for (std::size_t t = 0; t < um.tets.size(); ++t)
      if (open[t]) merged.push_back({u[um.tets[t][0]], u[um.tets[t][1]], u[um.tets[t][2]], u[um.tets[t][3]]});
  }

  std::size_t total = merged.size();
  for (const auto& p : proven) total += p.size();
  out.tets.reserve(total);
  for (const auto& p : proven) out.tets.insert(out.tets.end(), p.begin(), p.end());
  out.tets.insert(out.tets.end(), merged.begin(), merged.end());
  TetMesh all{points, {}};
  all.tets = std::move(out.tets);
  out.adjacency = build_tet_adjacency(all);
  out.tets = std::move(all.tets);
  if (const char* why = check_delaunay(out, points.size())) return one_run(points, why, slabs, out.merged_points);
  return out;
}

}  // namespace hexflow::kernels::detail
