#include "csg/surface_cleanup.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

#include "hexflow/engine/errors.h"

namespace hexflow::datasets::csg {

namespace {

constexpr int kMaxPasses = 16;

class Editor {
 public:
  explicit Editor(TriSurface& s) : s_(s), alive_(s.tris.size(), 1), star_(s.points.size()) {
    for (std::size_t t = 0; t < s.tris.size(); ++t)
      for (index_t v : s.tris[t]) star_[v].push_back(static_cast<index_t>(t));
  }

  // Collapses edges shorter than min_edge, shortest first; the number collapsed.
  std::size_t collapse_needles(double min_edge) {
    std::vector<std::tuple<double, index_t, index_t>> edges;
    for (std::size_t t = 0; t < s_.tris.size(); ++t) {
      if (!alive_[t]) continue;
      for (int k = 0; k < 3; ++k) {
        const index_t a = s_.tris[t][k], b = s_.tris[t][(k + 1) % 3];
        const double len = (s_.points[a] - s_.points[b]).norm();
        if (a < b && len < min_edge) edges.emplace_back(len, a, b);
      }
    }
    std::sort(edges.begin(), edges.end());
    std::size_t done = 0;
    for (const auto& [len, a, b] : edges)
      if ((s_.points[a] - s_.points[b]).norm() < min_edge && collapse(a, b)) ++done;
    return done;
  }

  // Flips the longest edge of each triangle with an angle above max_angle; the number flipped.
  std::size_t flip_caps(double max_angle) {
    const double cos_max = std::cos(max_angle);
    std::size_t done = 0;
    for (std::size_t t = 0; t < s_.tris.size(); ++t) {
      if (!alive_[t]) continue;
      const Tri& f = s_.tris[t];
      for (int k = 0; k < 3; ++k) {  // the angle at f[k], opposite the edge f[k+1] f[k+2]
        const Vec3 u = s_.points[f[(k + 1) % 3]] - s_.points[f[k]], w = s_.points[f[(k + 2) % 3]] - s_.points[f[k]];
        const double nu = u.norm(), nw = w.norm();
        if (nu > 0 && nw > 0 && u.dot(w) < cos_max * nu * nw) {
          if (flip(static_cast<index_t>(t), k)) ++done;
          break;
        }
      }
    }
    return done;
  }

  std::vector<Tri> live_triangles() const {
    std::vector<Tri> kept;
    kept.reserve(s_.tris.size());
    for (std::size_t t = 0; t < s_.tris.size(); ++t)
      if (alive_[t]) kept.push_back(s_.tris[t]);
    return kept;
  }

 private:
  Vec3 area(const Tri& f) const { return triangle_area_vector(s_.points[f[0]], s_.points[f[1]], s_.points[f[2]]); }

  bool has(index_t t, index_t v) const { return s_.tris[t][0] == v || s_.tris[t][1] == v || s_.tris[t][2] == v; }

  std::vector<index_t> neighbours(index_t v) const {
    std::vector<index_t> n;
    for (index_t t : star_[v])
      for (index_t w : s_.tris[t])
        if (w != v) n.push_back(w);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }

  bool has_triangle(index_t a, index_t b, index_t c) const {
    for (index_t t : star_[a])
      if (has(t, b) && has(t, c)) return true;
    return false;
  }

  void unlink(index_t v, index_t t) { std::erase(star_[v], t); }

  // Merges b into a at the edge's midpoint.
  bool collapse(index_t a, index_t b) {
    std::vector<index_t> shared;
    for (index_t t : star_[a])
      if (has(t, b)) shared.push_back(t);
    if (shared.size() != 2) return false;
    // Link condition: a and b have exactly the two opposite vertices of the shared triangles
    // as common neighbours (else the collapse pinches the surface).
    std::vector<index_t> na = neighbours(a), nb = neighbours(b), common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    if (common.size() != 2) return false;
    // ... and the edge between those two is not in both links (a tetrahedron-like pocket: the
    // collapse would leave two triangles on the same three vertices).
    if (has_triangle(a, common[0], common[1]) && has_triangle(b, common[0], common[1])) return false;
    const Vec3 mid = 0.5 * (s_.points[a] + s_.points[b]);
    auto moved = [&](index_t x) -> const Vec3& { return x == a || x == b ? mid : s_.points[x]; };
    for (index_t v : {a, b})
      for (index_t t : star_[v]) {
        if (has(t, a) && has(t, b)) continue;
        const Tri& f = s_.tris[t];
        const Vec3 after = triangle_area_vector(moved(f[0]), moved(f[1]), moved(f[2]));
        if (!(after.dot(area(f)) > 0)) return false;  // the collapse turns a triangle over
      }
    s_.points[a] = mid;
    for (index_t t : shared) {
      alive_[t] = 0;
      for (index_t v : s_.tris[t]) unlink(v, t);
    }
    for (index_t t : star_[b]) {
      for (index_t& x : s_.tris[t])
        if (x == b) x = a;
      star_[a].push_back(t);
    }
    star_[b].clear();
    return true;
  }

  // Flips the edge opposite corner k of triangle t.
  bool flip(index_t t, int k) {
    const index_t p = s_.tris[t][k], u = s_.tris[t][(k + 1) % 3], v = s_.tris[t][(k + 2) % 3];
    index_t other = kInvalid;
    for (index_t c : star_[u])
      if (c != t && has(c, v)) {
        if (other != kInvalid) return false;  // a non-manifold edge: leave it
        other = c;
      }
    if (other == kInvalid) return false;
    index_t w = kInvalid;
    for (index_t x : s_.tris[other])
      if (x != u && x != v) w = x;
    for (index_t c : star_[p])
      if (has(c, w)) return false;  // the edge p w exists already
    // t = (p, u, v) counter-clockwise, other = (v, u, w): the quad p u w v, split along p w.
    const Tri t_new{p, u, w}, other_new{p, w, v};
    const Vec3 reference = area(s_.tris[other]);  // the cap's own normal is noise
    if (!(area(t_new).dot(reference) > 0) || !(area(other_new).dot(reference) > 0)) return false;
    s_.tris[t] = t_new;
    s_.tris[other] = other_new;
    unlink(v, t);
    unlink(u, other);
    star_[w].push_back(t);
    star_[p].push_back(other);
    return true;
  }

  TriSurface& s_;
  std::vector<std::uint8_t> alive_;
  std::vector<std::vector<index_t>> star_;
};

}  // namespace

SliverCleanup remove_slivers(TriSurface& s, double min_edge, double max_angle_degrees) {
  HEXFLOW_ASSERT(min_edge >= 0 && max_angle_degrees > 90 && max_angle_degrees < 180);
  SliverCleanup out;
  Editor e(s);
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    const std::size_t collapsed = e.collapse_needles(min_edge);
    const std::size_t flipped = e.flip_caps(max_angle_degrees * std::numbers::pi / 180);
    out.collapsed_edges += collapsed;
    out.flipped_edges += flipped;
    if (collapsed + flipped == 0) break;
  }
  s.tris = e.live_triangles();
  return out;
}

}  // namespace hexflow::datasets::csg
