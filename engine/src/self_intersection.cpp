#include "hexflow/engine/self_intersection.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hexflow/engine/aabb_tree.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

namespace {
using Tri3 = std::array<Vec3, 3>;

// Sign of the 2D orientation after dropping coordinate `drop`, exact: the projected points (that
// coordinate zeroed, which is exact) and one lifted by 1 along it give orient3d that sign.
// Plain floating point here called nearly collinear points (Steiner points along a cap's
// radius) collinear with one pair and not with another, and reported disjoint triangles as
// meeting.
int orient2d_exact(const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
  Vec3 pa = a, pb = b, pc = c;
  pa[drop] = pb[drop] = pc[drop] = 0;
  Vec3 lift = pa;
  lift[drop] = 1;
  return orient3d(pa, pb, pc, lift);
}

// The same sign, (b - a) x (c - a) along `drop` (the lifted determinant's value), decided in
// floating point where the error bound allows (Shewchuk's ccwerrboundA is 1.5 eps; this is
// 4 eps) and far from underflow; the shortcuts below call it several times per pair.
int orient2d(const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
  const int i = drop == 2 ? 0 : drop + 1, j = drop == 0 ? 2 : drop - 1;
  const double l = (b[i] - a[i]) * (c[j] - a[j]), r = (b[j] - a[j]) * (c[i] - a[i]);
  const double det = l - r, sum = std::abs(l) + std::abs(r);
  const double bound = 4.0 * std::numeric_limits<double>::epsilon() * sum;
  if (sum > 1e-250) {
    if (det > bound) return 1;
    if (det < -bound) return -1;
  }
  return orient2d_exact(a, b, c, drop);
}

int dominant_axis(const Tri3& t) {
  const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]).cwiseAbs();
  return n.x() >= n.y() && n.x() >= n.z() ? 0 : (n.y() >= n.z() ? 1 : 2);
}

// Closed segments [a,b] and [c,d] in the plane meet.
bool segments_meet_2d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int drop) {
  const int s1 = orient2d(a, b, c, drop), s2 = orient2d(a, b, d, drop);
  const int s3 = orient2d(c, d, a, drop), s4 = orient2d(c, d, b, drop);
  if (s1 * s2 > 0 || s3 * s4 > 0) return false;
  if (s1 == 0 && s2 == 0) {  // collinear: overlapping projections on the line
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    const int k = std::abs(b[u] - a[u]) >= std::abs(b[v] - a[v]) ? u : v;
    return std::max(std::min(a[k], b[k]), std::min(c[k], d[k])) <= std::min(std::max(a[k], b[k]), std::max(c[k], d[k]));
  }
  return true;
}

bool point_in_triangle_2d(const Vec3& p, const Tri3& t, int drop) {
  const int s0 = orient2d(t[0], t[1], p, drop), s1 = orient2d(t[1], t[2], p, drop),
            s2 = orient2d(t[2], t[0], p, drop);
  return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

bool coplanar_triangles_meet(const Tri3& a, const Tri3& b) {
  const int drop = dominant_axis(a);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet_2d(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3], drop)) return true;
  return point_in_triangle_2d(a[0], b, drop) || point_in_triangle_2d(b[0], a, drop);
}

// Closed segment [p,q] meets closed triangle t (t not degenerate); sp, sq: the sides of p and
// q of t's plane (orient3d(t, p), orient3d(t, q)), which callers often know already.
bool segment_meets_triangle(const Vec3& p, const Vec3& q, const Tri3& t, int sp, int sq) {
  if (sp * sq > 0) return false;
  if (sp == 0 && sq == 0) {
    const int drop = dominant_axis(t);
    for (int j = 0; j < 3; ++j)
      if (segments_meet_2d(p, q, t[j], t[(j + 1) % 3], drop)) return true;
    return point_in_triangle_2d(p, t, drop);
  }
  // The crossing point is inside t iff the segment turns the same way around all three edges.
  const int s0 = orient3d(p, q, t[0], t[1]), s1 = orient3d(p, q, t[1], t[2]), s2 = orient3d(p, q, t[2], t[0]);
  return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

// All three corners strictly on one side of a plane.
bool one_side(const int s[3]) { return (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0); }

// Disjoint vertex sets: some edge of one triangle meets the other (that is where the
// intersection segment of two non-coplanar triangles ends), or they overlap in a common plane.
// Each corner's side of the other plane is computed once: a triangle strictly on one side of
// the other's plane cannot meet it (most pairs of nearby boundary triangles), and the edge
// tests reuse the sides.
bool disjoint_triangles_meet(const Tri3& a, const Tri3& b) {
  int sb[3], sa[3];  // b's corners against a's plane, a's against b's
  for (int i = 0; i < 3; ++i) sb[i] = orient3d(a[0], a[1], a[2], b[i]);
  if (sb[0] == 0 && sb[1] == 0 && sb[2] == 0) return coplanar_triangles_meet(a, b);
  if (one_side(sb)) return false;
  for (int i = 0; i < 3; ++i) sa[i] = orient3d(b[0], b[1], b[2], a[i]);
  if (one_side(sa)) return false;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (segment_meets_triangle(a[i], a[j], b, sa[i], sa[j])) return true;
    if (segment_meets_triangle(b[i], b[j], a, sb[i], sb[j])) return true;
  }
  return false;
}

// Direction x strictly inside the wedge (d, e) at a common apex, in the plane.
bool strictly_inside_wedge(const Vec3& apex, const Vec3& d, const Vec3& e, const Vec3& x, int drop) {
  const int s = orient2d(apex, d, e, drop);
  return s != 0 && orient2d(apex, d, x, drop) == s && orient2d(apex, x, e, drop) == s;
}
// Shortcuts that prove two triangles apart in a projection along `drop` (exact signs, so never
// wrong, only sometimes inconclusive). On the flat faces of CAD parts neighbouring boundary
// triangles are coplanar up to rounding, where every 3D orientation of the full test needs the
// exact arithmetic; in the projection they are well apart. (Shared corners: none, or one.)

// Some edge line of one projected triangle has the whole other one strictly outside: disjoint
// projections, so disjoint triangles. (Two disjoint convex polygons always have such an edge,
// so coplanar disjoint pairs are all decided here.)
bool projections_apart(const Tri3& a, const Tri3& b, int drop) {
  auto outside_an_edge = [drop](const Tri3& t, const Tri3& o) {
    const int side = orient2d(t[0], t[1], t[2], drop);
    if (side == 0) return false;  // a projection without area: its edges prove nothing
    for (int k = 0; k < 3; ++k) {
      const Vec3 &p = t[k], &q = t[(k + 1) % 3];
      if (orient2d(p, q, o[0], drop) == -side && orient2d(p, q, o[1], drop) == -side &&
          orient2d(p, q, o[2], drop) == -side)
        return true;
    }
    return false;
  };
  return outside_an_edge(a, b) || outside_an_edge(b, a);
}

// Whether direction x (from apex s) lies in the closed wedge from d to e, side = orient2d(s, d,
// e) != 0: x = alpha d + beta e with alpha, beta >= 0.
bool in_closed_wedge(const Vec3& s, const Vec3& d, const Vec3& e, const Vec3& x, int side, int drop) {
  return orient2d(s, d, x, drop) * side >= 0 && orient2d(s, x, e, drop) * side >= 0;
}

// Triangles (s, a1, a2) and (s, b1, b2) whose projected wedges at s (both with area) share the
// apex only: no boundary ray of one lies in the other (two wedges narrower than a half-plane
// that overlap always have one). Then every common point projects to s, and a, projected one
// to one, has only s there: they meet at s alone.
bool wedges_apart(const Vec3& s, const Vec3& a1, const Vec3& a2, const Vec3& b1, const Vec3& b2, int drop) {
  const int sa = orient2d(s, a1, a2, drop), sb = orient2d(s, b1, b2, drop);
  if (sa == 0 || sb == 0) return false;
  return !in_closed_wedge(s, a1, a2, b1, sa, drop) && !in_closed_wedge(s, a1, a2, b2, sa, drop) &&
         !in_closed_wedge(s, b1, b2, a1, sb, drop) && !in_closed_wedge(s, b1, b2, a2, sb, drop);
}

bool intersect(const Tri3& a, const Tri3& b, bool shortcuts) {
  // Shared vertices (by exact position), each corner matched at most once. Degenerate
  // triangles (repeated corners) are not handled here: callers skip them.
  int sa[3], sb[3], n = 0;
  bool used_b[3] = {false, false, false};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!used_b[j] && a[i] == b[j]) {
        sa[n] = i, sb[n] = j, ++n;
        used_b[j] = true;
        break;
      }
  if (n == 0) return !(shortcuts && projections_apart(a, b, dominant_axis(a))) && disjoint_triangles_meet(a, b);
  if (n >= 3) return true;  // the same triangle twice
  if (n == 2) {
    // Sharing an edge: only a fold-over (coplanar, both on the same side) is an intersection.
    // The sides first: the 3D test is the one that needs the exact arithmetic on flat faces.
    const int oa = 3 - sa[0] - sa[1], ob = 3 - sb[0] - sb[1];
    const int drop = dominant_axis(a);
    if (orient2d(a[sa[0]], a[sa[1]], a[oa], drop) != orient2d(a[sa[0]], a[sa[1]], b[ob], drop)) return false;
    return orient3d(a[0], a[1], a[2], b[ob]) == 0;
  }
  // One shared vertex s: beyond s the triangles meet iff an opposite edge meets the other
  // triangle, or (coplanar) their wedges at s overlap.
  // The sides of b1, b2 of a's plane decide three cases at once: both strictly on one side (b
  // touches that plane at s alone), both on it (coplanar), or else the edge tests.
  const Vec3& s = a[sa[0]];
  const Vec3 &a1 = a[(sa[0] + 1) % 3], &a2 = a[(sa[0] + 2) % 3], &b1 = b[(sb[0] + 1) % 3], &b2 = b[(sb[0] + 2) % 3];
  if (shortcuts && wedges_apart(s, a1, a2, b1, b2, dominant_axis(a))) return false;
  const int o1 = orient3d(a[0], a[1], a[2], b1), o2 = orient3d(a[0], a[1], a[2], b2);
  if (o1 * o2 > 0) return false;
  const bool coplanar = o1 == 0 && o2 == 0;
  if (!coplanar) {
    const int p1 = orient3d(b[0], b[1], b[2], a1), p2 = orient3d(b[0], b[1], b[2], a2);
    if (p1 * p2 > 0) return false;
    return segment_meets_triangle(a1, a2, b, p1, p2) || segment_meets_triangle(b1, b2, a, o1, o2);
  }
  if (segment_meets_triangle(a1, a2, b, 0, 0) || segment_meets_triangle(b1, b2, a, 0, 0)) return true;
  const int drop = dominant_axis(a);
  return strictly_inside_wedge(s, a1, a2, b1, drop) || strictly_inside_wedge(s, a1, a2, b2, drop) ||
         strictly_inside_wedge(s, b1, b2, a1, drop) || strictly_inside_wedge(s, b1, b2, a2, drop);
}
}  // namespace

bool triangles_intersect(const Tri3& a, const Tri3& b) { return intersect(a, b, true); }

namespace detail {
bool triangles_intersect_without_shortcuts(const Tri3& a, const Tri3& b) { return intersect(a, b, false); }
}  // namespace detail

SelfIntersections find_self_intersections(const TriSurface& surface) {
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  const std::size_t nt = surface.tris.size();
  std::vector<BoundingBox> boxes(nt);
  // Degenerate triangles (repeated corners, zero area) have no interior to intersect; they are
  // reported by check_surface, and skipped here.
  std::vector<std::uint8_t> skip(nt, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const Tri& f = surface.tris[t];
    for (index_t v : f) boxes[t].extend(surface.points[v]);
    const Vec3 &p0 = surface.points[f[0]], &p1 = surface.points[f[1]], &p2 = surface.points[f[2]];
    skip[t] = p0 == p1 || p1 == p2 || p0 == p2 || (p1 - p0).cross(p2 - p0).squaredNorm() == 0;
  }
  const AabbTree tree(boxes);
  auto corners = [&](std::size_t t) {
    const Tri& f = surface.tris[t];
    return Tri3{surface.points[f[0]], surface.points[f[1]], surface.points[f[2]]};
  };
  // Per triangle: how many later triangles it hits, and the first one (deterministic).
  std::vector<std::uint32_t> hits(nt, 0);
  std::vector<index_t> first(nt, kInvalid);
  // In the tree's order: consecutive queries walk the same nodes.
  const std::span<const std::size_t> order = tree.order();
  oneapi::tbb::parallel_for(Range(0, nt, 256), [&](const Range& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const std::size_t i = order[k];
      if (skip[i]) continue;
      const Tri3 a = corners(i);
      tree.for_each_overlap(boxes[i], [&](std::size_t j) {
        if (j <= i || skip[j] || !triangles_intersect(a, corners(j))) return;
        ++hits[i];
        first[i] = std::min<index_t>(first[i], static_cast<index_t>(j));
      });
    }
  });
  SelfIntersections out;
  for (std::size_t i = 0; i < nt; ++i) {
    out.count += hits[i];
    if (hits[i] && out.examples.size() < 16) out.examples.emplace_back(static_cast<index_t>(i), first[i]);
  }
  return out;
}

}  // namespace hexflow
