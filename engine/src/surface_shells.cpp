#include "hexflow/engine/surface_shells.h"

#include <oneapi/tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace hexflow {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Signed solid angle of triangle (a, b, c) seen from the origin (Van Oosterom and Strackee).
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2 * std::atan2(num, den);
}

// Distance along the unit ray o + t d (t > 0) to triangle (a, b, c), or infinity (Moller-Trumbore).
// Barycentric tests with a small margin: a ray through a shared edge must hit one of its two
// triangles, and a spurious near-hit only shortens the reach (safe).
double ray_hit(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  constexpr double kMargin = 1e-9;
  const Vec3 e1 = b - a, e2 = c - a, q = d.cross(e2);
  const double det = e1.dot(q);
  if (std::abs(det) < 1e-300) return std::numeric_limits<double>::infinity();
  const Vec3 s = o - a;
  const double u = s.dot(q) / det;
  if (u < -kMargin || u > 1 + kMargin) return std::numeric_limits<double>::infinity();
  const Vec3 r = s.cross(e1);
  const double v = d.dot(r) / det;
  if (v < -kMargin || u + v > 1 + kMargin) return std::numeric_limits<double>::infinity();
  const double t = e2.dot(r) / det;
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

// Whether the line p + t d (any t) meets the box (slab test; a zero component of d needs p
// inside that slab).
bool line_meets_box(const Vec3& p, const Vec3& d, const BoundingBox& b) {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (p[k] < b.min[k] || p[k] > b.max[k]) return false;
      continue;
    }
    double t0 = (b.min[k] - p[k]) / d[k], t1 = (b.max[k] - p[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0), hi = std::min(hi, t1);
  }
  return lo <= hi;
}

index_t find_root(std::vector<index_t>& parent, index_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

}  // namespace

double winding_number(const TriSurface& surface, const Vec3& p) {
  double sum = 0;
  for (const Tri& t : surface.tris)
    sum += solid_angle(surface.points[t[0]] - p, surface.points[t[1]] - p, surface.points[t[2]] - p);
  return sum / (4 * kPi);
}

SurfaceShells analyze_shells(const TriSurface& surface) {
  SurfaceShells out;
  const std::size_t nv = surface.points.size(), nt = surface.tris.size();
  if (nt == 0) return out;
  // Shells = vertex-connected components (a closed manifold surface has no shells meeting at a
  // vertex), numbered by their first triangle.
  std::vector<index_t> parent(nv);
  std::iota(parent.begin(), parent.end(), index_t{0});
  for (const Tri& t : surface.tris)
    for (int k = 1; k < 3; ++k) {
      const index_t a = find_root(parent, t[0]), b = find_root(parent, t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<index_t> shell_of_root(nv, kInvalid), shell(nt);
  std::vector<BoundingBox> box;
  std::vector<std::size_t> probe;  // the largest triangle of each shell (first among equals)
  std::vector<double> probe_area;
  for (std::size_t t = 0; t < nt; ++t) {
    const Tri& f = surface.tris[t];
    index_t& s = shell_of_root[find_root(parent, f[0])];
    if (s == kInvalid) {
      s = static_cast<index_t>(box.size());
      box.emplace_back();
      probe.push_back(t);
      probe_area.push_back(-1);
    }
    shell[t] = s;
    for (index_t v : f) box[s].extend(surface.points[v]);
    const Vec3 &a = surface.points[f[0]], &b = surface.points[f[1]], &c = surface.points[f[2]];
    const double area = (b - a).cross(c - a).norm();
    if (area > probe_area[s]) probe_area[s] = area, probe[s] = t;
  }
  out.count = box.size();

  // Triangles grouped by shell, in order.
  std::vector<std::size_t> first(out.count + 1, 0), order(nt);
  for (std::size_t t = 0; t < nt; ++t) ++first[shell[t] + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < nt; ++t) order[fill[shell[t]]++] = t;
  }
  auto corners = [&](std::size_t t) {
    const Tri& g = surface.tris[t];
    return std::array<Vec3, 3>{surface.points[g[0]], surface.points[g[1]], surface.points[g[2]]};
  };

  // Boxes grown a little for the line test, so that rounding never drops a shell in the way.
  std::vector<BoundingBox> padded(box);
  for (BoundingBox& b : padded) {
    const Vec3 pad = Vec3::Constant(1e-6 * b.diagonal() + 1e-300);
    b.min -= pad, b.max += pad;
  }

  // Per shell: the winding numbers just outside and just inside its probe triangle, and its own
  // winding number outside it (-1 for a cavity shell, whose normals face the void it encloses).
  std::vector<double> w_out(out.count), w_in(out.count), w_own(out.count);
  std::vector<Vec3> p_out(out.count);
  std::vector<std::uint8_t> misplaced(out.count, 0);
  oneapi::tbb::parallel_for(std::size_t{0}, out.count, [&](std::size_t s) {
    const auto [a, b, c] = corners(probe[s]);
    const Vec3 centroid = (a + b + c) / 3.0;
    const Vec3 n = (b - a).cross(c - a).normalized();
    // At most a tenth of the triangle's size, and under half the way to any other triangle
    // (only shells whose box the normal line crosses can be in the way).
    double reach_out = 0.1 * std::sqrt(0.5 * probe_area[s]), reach_in = reach_out;
    for (std::size_t s2 = 0; s2 < out.count; ++s2) {
      if (!line_meets_box(centroid, n, padded[s2])) continue;
      for (std::size_t k = first[s2]; k != first[s2 + 1]; ++k) {
        if (order[k] == probe[s]) continue;
        const auto [ga, gb, gc] = corners(order[k]);
        reach_out = std::min(reach_out, 0.5 * ray_hit(centroid, n, ga, gb, gc));
        reach_in = std::min(reach_in, 0.5 * ray_hit(centroid, -n, ga, gb, gc));
      }
    }
    const Vec3 po = centroid + reach_out * n, pi = centroid - reach_in * n;
    // Exactly on the sides they stand for (a reach within rounding of the triangle would not be).
    const int side = orient3d(a, b, c, a + n);
    misplaced[s] = side == 0 || orient3d(a, b, c, po) != side || orient3d(a, b, c, pi) != -side;
    double so = 0, si = 0, own = 0;
    for (std::size_t s2 = 0; s2 < out.count; ++s2) {
      // A closed shell whose box holds neither point winds 0 times around both.
      if (!box[s2].contains(po) && !box[s2].contains(pi)) continue;
      for (std::size_t k = first[s2]; k != first[s2 + 1]; ++k) {
        const auto [ga, gb, gc] = corners(order[k]);
        const double o = solid_angle(ga - po, gb - po, gc - po);
        so += o;
        si += solid_angle(ga - pi, gb - pi, gc - pi);
        if (s2 == s) own += o;
      }
    }
    w_out[s] = so / (4 * kPi);
    w_in[s] = si / (4 * kPi);
    w_own[s] = own / (4 * kPi);
    p_out[s] = po;
  });
  for (std::size_t s = 0; s < out.count; ++s) {
    if (misplaced[s]) {
      out.problem = "the shell of triangle " + std::to_string(probe[s]) +
                    ": no point next to its largest triangle is clear of the rest of the surface";
      return out;
    }
    const long wo = std::lround(w_out[s]), wi = std::lround(w_in[s]);
    if (wo != 0 || wi != 1) {
      out.problem = "the shell of triangle " + std::to_string(probe[s]) + " (" + std::to_string(s + 1) + " of " +
                    std::to_string(out.count) + ") does not nest into a solid: the surface winds " +
                    std::to_string(wi) + " times just inside it and " + std::to_string(wo) +
                    " times just outside (nested shells of the same orientation, or an inward shell outside the others)";
      return out;
    }
    if (std::lround(w_own[s]) == -1) out.cavity_points.push_back(p_out[s]);
  }
  return out;
}

}  // namespace hexflow
