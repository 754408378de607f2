// Shape measures: quad corner angles, the paper's Q(H) terms, and the hex scaled Jacobian.
#include "detail/quality.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hexflow::kernels {

namespace {
double angle_between(const Vec3& u, const Vec3& v) {
  const double nu = u.norm(), nv = v.norm();
  if (nu == 0 || nv == 0) return std::numbers::pi;  // a degenerate corner counts as the worst angle
  return std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0));
}
}  // namespace

namespace detail {

std::array<double, 4> quad_corner_angles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3* q[4] = {&a, &b, &c, &d};
  std::array<double, 4> out{};
  for (int k = 0; k < 4; ++k) {
    const Vec3& p = *q[k];
    out[static_cast<std::size_t>(k)] = angle_between(*q[(k + 1) % 4] - p, *q[(k + 3) % 4] - p);
  }
  return out;
}

double max_corner_deviation(const std::array<double, 4>& angles) {
  double worst = 0;
  for (double ang : angles) worst = std::max(worst, std::abs(ang - std::numbers::pi / 2));
  return worst;
}

double quad_bend(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int diagonal) {
  const Vec3* q[4] = {&a, &b, &c, &d};
  // Both triangle normals point the same way (outward) for a consistently ordered quad.
  const int s = diagonal == 0 ? 0 : 1;
  const Vec3& p0 = *q[s];
  const Vec3 n1 = (*q[s + 1] - p0).cross(*q[(s + 2) % 4] - p0);
  const Vec3 n2 = (*q[(s + 2) % 4] - p0).cross(*q[(s + 3) % 4] - p0);
  return angle_between(n1, n2);
}

double quad_error(const std::array<double, 4>& angles, double bend) {
  double corners = 0;
  for (double ang : angles) {
    const double dev = ang - std::numbers::pi / 2;
    corners += dev * dev;
  }
  return bend * bend + 0.25 * corners;
}

}  // namespace detail

double hex_scaled_jacobian(std::span<const Vec3> points, const std::array<index_t, 8>& h) {
  // Right-handed neighbour triples per corner in VTK order (Verdict's hex_scaled_jacobian).
  static constexpr int kNbr[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                     {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  auto P = [&](int k) -> const Vec3& { return points[h[static_cast<std::size_t>(k)]]; };
  auto det_unit = [](Vec3 u, Vec3 v, Vec3 w) {
    const double nu = u.norm(), nv = v.norm(), nw = w.norm();
    if (nu == 0 || nv == 0 || nw == 0) return -1.0;  // a collapsed edge: treat as fully inverted
    return (u / nu).dot((v / nv).cross(w / nw));
  };
  double sj = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {
    const Vec3& p = P(k);
    sj = std::min(sj, det_unit(P(kNbr[k][0]) - p, P(kNbr[k][1]) - p, P(kNbr[k][2]) - p));
  }
  const Vec3 x1 = (P(1) - P(0)) + (P(2) - P(3)) + (P(5) - P(4)) + (P(6) - P(7));
  const Vec3 x2 = (P(3) - P(0)) + (P(2) - P(1)) + (P(7) - P(4)) + (P(6) - P(5));
  const Vec3 x3 = (P(4) - P(0)) + (P(5) - P(1)) + (P(6) - P(2)) + (P(7) - P(3));
  return std::min(sj, det_unit(x1, x2, x3));
}

}  // namespace hexflow::kernels
