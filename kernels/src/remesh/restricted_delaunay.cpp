#include "restricted_delaunay.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <numeric>

#include "slab_delaunay.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/hash.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/tet_adjacency.h"

namespace hexflow::kernels::detail {

namespace {
constexpr std::size_t kFarCorners = 8;

// Circumcentre of a tet; non-finite only for an exactly flat tet, which a Delaunay
// tetrahedralization does not contain.
Vec3 circumcentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double det = 2.0 * u.dot(v.cross(w));
  return a + (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v)) / det;
}

// The corners of the box of the seeds and the solid grown by twice its diagonal on every side,
// each moved by a different fraction of the diagonal (eight corners of a box are
// co-spherical). A tet with a corner has its circumcentre outside the solid (a ball from inside
// the box reaching a corner would hold every seed), so no inside tet changes: the corners' tets
// replace outside tets and the hull's rays only, and the restricted facets stay the same. With
// them the hull is theirs, which lets the Delaunay triangulation be cut into slabs.
void add_far_corners(std::vector<Vec3>& points, const BoundingBox& solid) {
  BoundingBox box = bounding_box(points);
  box.extend(solid);
  const double diagonal = std::max(box.diagonal(), 1e-300);
  const Vec3 centre = 0.5 * (box.min + box.max), half = 0.5 * box.extent() + Vec3::Constant(2 * diagonal);
  for (std::uint64_t k = 0; k < kFarCorners; ++k) {
    const Vec3 sign((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    points.push_back(centre + sign.cwiseProduct(half) + jitter_offset(1000003 + k, 0.05 * diagonal));
  }
}
}  // namespace

Vec3 jitter_offset(std::uint64_t i, double amplitude) {
  Vec3 d;
  for (std::uint64_t k = 0; k < 3; ++k) {
    // 53 random bits -> [-1, 1) exactly, the same on every platform.
    const double u = static_cast<double>(splitmix64(3 * i + k) >> 11) * 0x1.0p-52 - 1.0;
    d[static_cast<Eigen::Index>(k)] = amplitude * u;
  }
  return d;
}

RestrictedDelaunay restricted_delaunay(const std::vector<Vec3>& original, const SolidClassifier& solid, double jitter) {
  RestrictedDelaunay r;
  TetMesh del;
  del.points.resize(original.size());
  for (std::size_t i = 0; i < original.size(); ++i) del.points[i] = original[i] + jitter_offset(i, jitter);
  add_far_corners(del.points, solid.bounds());
  const std::vector<Vec3>& seeds = del.points;
  SlabDelaunay sd = slab_delaunay(seeds, delaunay_slabs(original.size()), kFarCorners);
  r.delaunay_slabs = sd.slabs;
  r.delaunay_merged_points = sd.merged_points;
  r.delaunay_fallback = sd.fallback;
  del.tets = std::move(sd.tets);
  const std::size_t nt = del.tets.size();
  r.centres.resize(nt);
  r.inside.resize(nt);
  // Every centre classified afresh each round: the far cells answer most of them at once, which
  // was cheaper than looking up the earlier rounds' labels in a hash map (0.02 s against 0.05 s
  // for the 210 k tets of the 1 M engine block's rounds, at 1 thread).
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, nt, kGrainQuery),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& range) {
                              for (std::size_t t = range.begin(); t != range.end(); ++t) {
                                Tet c = del.tets[t];
                                std::sort(c.begin(), c.end());  // the same centre in every round
                                Vec3 x = circumcentre(seeds[c[0]], seeds[c[1]], seeds[c[2]], seeds[c[3]]);
                                // An unusable centre (flat tet within rounding) gets the centroid:
                                // any single label per tet keeps the surface consistent.
                                if (!x.allFinite())
                                  x = 0.25 * (seeds[c[0]] + seeds[c[1]] + seeds[c[2]] + seeds[c[3]]);
                                r.centres[t] = x;
                                r.inside[t] = solid.inside(x) ? 1 : 0;
                              }
                            });
  const TetAdjacency& adj = sd.adjacency;
  if (adj.num_nonmanifold_facets)
    throw InternalError("TetGen's Delaunay tetrahedralization has non-manifold facets", std::source_location::current());
  for (std::size_t t = 0; t < nt; ++t) {
    if (!r.inside[t]) continue;
    for (unsigned lf = 0; lf < 4; ++lf) {
      const FacetId g = adj.opposite[facet_of(static_cast<TetId>(t), lf)];
      const index_t other = g == kBorder ? kInvalid : tet_of(g);
      if (other != kInvalid && r.inside[other]) continue;
      const auto& fv = kTetFacetVerts[lf];
      const Tet& c = del.tets[t];
      Tri f{c[fv[0]], c[fv[1]], c[fv[2]]};
      std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());  // the same orientation
      r.tris.push_back(f);
      r.tri_inner.push_back(static_cast<index_t>(t));
      r.tri_outer.push_back(other);
    }
  }
  // The tets come in an order that depends on the slabs and on TetGen's shuffles; the
  // triangles (each facet once, its smallest vertex first) are put in one order of their own.
  std::vector<index_t> order(r.tris.size());
  std::iota(order.begin(), order.end(), index_t{0});
  oneapi::tbb::parallel_sort(order.begin(), order.end(), [&](index_t a, index_t b) { return r.tris[a] < r.tris[b]; });
  auto permuted = [&](const auto& v) {
    std::remove_cvref_t<decltype(v)> out(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
    return out;
  };
  r.tris = permuted(r.tris);
  r.tri_inner = permuted(r.tri_inner);
  r.tri_outer = permuted(r.tri_outer);
  r.tets = std::move(del.tets);
  r.points = std::move(del.points);
  return r;
}

std::vector<ManifoldDefect> find_manifold_defects(const std::vector<Tri>& tris, std::size_t num_vertices) {
  std::vector<ManifoldDefect> defects;
  // Edges: sort (lo, hi, tri) and look for groups of other than two triangles.
  struct EdgeUse {
    index_t lo, hi, tri;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const index_t a = tris[t][k], b = tris[t][(k + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), static_cast<index_t>(t)});
    }
  // Both sorts are on unique keys (the triangle is part of each): the parallel sort's order is
  // the only one.
  oneapi::tbb::parallel_sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.tri < y.tri;
  });
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i != 2) {
      ManifoldDefect d;
      for (std::size_t k = i; k < j; ++k) d.tris.push_back(uses[k].tri);
      defects.push_back(std::move(d));
    }
    i = j;
  }
  // Vertices: the triangles around v, joined through the edges they share at v, must form one
  // fan. (vertex, tri) pairs sorted by vertex give each star.
  std::vector<std::pair<index_t, index_t>> star;
  star.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (index_t v : tris[t]) {
      HEXFLOW_ASSERT(v < num_vertices);
      star.emplace_back(v, static_cast<index_t>(t));
    }
  oneapi::tbb::parallel_sort(star.begin(), star.end());
  std::vector<index_t> parent;
  std::vector<std::pair<index_t, std::size_t>> spoke;  // (other vertex, local tri) around v
  for (std::size_t i = 0; i < star.size();) {
    std::size_t j = i;
    while (j < star.size() && star[j].first == star[i].first) ++j;
    const index_t v = star[i].first;
    const std::size_t n = j - i;
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), index_t{0});
    auto find = [&](index_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    spoke.clear();
    for (std::size_t k = 0; k < n; ++k)
      for (index_t w : tris[star[i + k].second])
        if (w != v) spoke.emplace_back(w, k);
    std::sort(spoke.begin(), spoke.end());
    for (std::size_t k = 1; k < spoke.size(); ++k)
      if (spoke[k].first == spoke[k - 1].first) {
        const index_t a = find(static_cast<index_t>(spoke[k].second)), b = find(static_cast<index_t>(spoke[k - 1].second));
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    std::size_t fans = 0;
    for (std::size_t k = 0; k < n; ++k) fans += find(static_cast<index_t>(k)) == k;
    if (fans > 1) {
      ManifoldDefect d;
      for (std::size_t k = 0; k < n; ++k) d.tris.push_back(star[i + k].second);
      defects.push_back(std::move(d));
    }
    i = j;
  }
  return defects;
}

Vec3 dual_crossing(const RestrictedDelaunay& rdt, std::size_t i, const SolidClassifier& solid) {
  const std::vector<Vec3>& seeds = rdt.points;
  Vec3 in = rdt.centres[rdt.tri_inner[i]];
  Vec3 out;
  const BoundingBox& box = solid.bounds();
  if (rdt.tri_outer[i] != kInvalid) {
    out = rdt.centres[rdt.tri_outer[i]];
  } else {
    // Hull facet: the dual is a ray along the facet's outward normal; a point beyond the
    // surface's bounding box is outside.
    const Tri& f = rdt.tris[i];
    const Vec3 n = triangle_area_vector(seeds[f[0]], seeds[f[1]], seeds[f[2]]).normalized();
    const double reach = box.diagonal() + (in - 0.5 * (box.min + box.max)).norm();
    out = in + 2 * reach * n;
  }
  // Bisection keeps in inside and out outside; 60 halvings exhaust double precision.
  for (int it = 0; it < 60; ++it) {
    const Vec3 mid = 0.5 * (in + out);
    if (mid == in || mid == out) break;
    (solid.inside(mid) ? in : out) = mid;
  }
  return solid.query(0.5 * (in + out)).point;
}

}  // namespace hexflow::kernels::detail
