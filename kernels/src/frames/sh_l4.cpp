#include "hexflow/kernels/frames/sh_l4.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <numbers>

namespace hexflow::kernels {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr int kSamples = 30;
// Exponents (i, j, k) of the quartic monomials.
constexpr int kMonomials[15][3] = {{4, 0, 0}, {3, 1, 0}, {3, 0, 1}, {2, 2, 0}, {2, 1, 1}, {2, 0, 2}, {1, 3, 0}, {1, 2, 1},
                                   {1, 1, 2}, {1, 0, 3}, {0, 4, 0}, {0, 3, 1}, {0, 2, 2}, {0, 1, 3}, {0, 0, 4}};

// Fixed generic directions (a Fibonacci sphere) and the pseudo-inverses of the basis sampled
// there: 9 functions for pure degree-4 data, 10 (with the constant) for f_Q which has one.
struct Sampling {
  std::array<Vec3, kSamples> dirs;
  Eigen::Matrix<double, 9, kSamples> pinv9;
  Eigen::Matrix<double, 9, kSamples> pinv10_deg4;  // rows 1..9 of the 10-function fit
  double ref_norm = 1;                              // |degree-4 part of x^4+y^4+z^4|
  // q(Q) from the 15 coefficients of the quartic form sum_a (Q_a . v)^4 (monomials
  // x^i y^j z^k, i+j+k = 4, in kMonomials order): exact and 4x cheaper than sampling.
  Eigen::Matrix<double, 9, 15> quartic_to_sh;

  Sampling() {
    const double golden = kPi * (3 - std::sqrt(5.0));
    Eigen::Matrix<double, kSamples, 9> y9;
    Eigen::Matrix<double, kSamples, 10> y10;
    for (int n = 0; n < kSamples; ++n) {
      const double z = 1 - (2 * n + 1) / double(kSamples), r = std::sqrt(1 - z * z), phi = golden * n;
      dirs[n] = Vec3(r * std::cos(phi), r * std::sin(phi), z);
      const SH9 b = sh4_basis(dirs[n]);
      y9.row(n) = b.transpose();
      y10(n, 0) = 1;
      y10.row(n).tail<9>() = b.transpose();
    }
    // Least-squares pseudo-inverses (Y^T Y)^-1 Y^T: Y has full column rank and is well
    // conditioned on these directions, and an orthogonal decomposition's templates cost ~40 s
    // of compile time for a computation done once.
    pinv9 = (y9.transpose() * y9).ldlt().solve(y9.transpose());
    const Eigen::Matrix<double, 10, kSamples> p10 = (y10.transpose() * y10).ldlt().solve(y10.transpose());
    pinv10_deg4 = p10.bottomRows<9>();
    Eigen::Matrix<double, kSamples, 1> f;
    for (int n = 0; n < kSamples; ++n) f(n) = dirs[n].array().pow(4).sum();
    ref_norm = (pinv10_deg4 * f).norm();
    Eigen::Matrix<double, kSamples, 15> mono;
    for (int n = 0; n < kSamples; ++n)
      for (int m = 0; m < 15; ++m)
        mono(n, m) = std::pow(dirs[n].x(), kMonomials[m][0]) * std::pow(dirs[n].y(), kMonomials[m][1]) *
                     std::pow(dirs[n].z(), kMonomials[m][2]);
    quartic_to_sh = pinv10_deg4 * mono / ref_norm;
  }
};

const Sampling& sampling() {
  static const Sampling s;
  return s;
}
}  // namespace

SH9 sh4_basis(const Vec3& v) {
  const double x = v.x(), y = v.y(), z = v.z(), x2 = x * x, y2 = y * y, z2 = z * z;
  const double ip = 1 / kPi;
  SH9 b;
  b[0] = 0.75 * std::sqrt(35 * ip) * x * y * (x2 - y2);
  b[1] = 0.75 * std::sqrt(35 * ip / 2) * y * z * (3 * x2 - y2);
  b[2] = 0.75 * std::sqrt(5 * ip) * x * y * (7 * z2 - 1);
  b[3] = 0.75 * std::sqrt(5 * ip / 2) * y * z * (7 * z2 - 3);
  b[4] = 3.0 / 16 * std::sqrt(ip) * (35 * z2 * z2 - 30 * z2 + 3);
  b[5] = 0.75 * std::sqrt(5 * ip / 2) * x * z * (7 * z2 - 3);
  b[6] = 3.0 / 8 * std::sqrt(5 * ip) * (x2 - y2) * (7 * z2 - 1);
  b[7] = 0.75 * std::sqrt(35 * ip / 2) * x * z * (x2 - 3 * y2);
  b[8] = 3.0 / 16 * std::sqrt(35 * ip) * (x2 * x2 - 6 * x2 * y2 + y2 * y2);
  return b;
}

SH9 sh4_reference() {
  SH9 q = SH9::Zero();
  q[4] = std::sqrt(7.0 / 12);
  q[8] = std::sqrt(5.0 / 12);
  return q;
}

SH9 sh4_of_frame(const Mat3& q) {
  // The 15 coefficients of sum_a (Q_a . v)^4 in kMonomials order, spelled out (hot: called
  // per vertex and per projection step).
  Eigen::Matrix<double, 15, 1> c = Eigen::Matrix<double, 15, 1>::Zero();
  for (int a = 0; a < 3; ++a) {
    const double x = q(0, a), y = q(1, a), z = q(2, a);
    const double x2 = x * x, y2 = y * y, z2 = z * z;
    c[0] += x2 * x2, c[1] += 4 * x2 * x * y, c[2] += 4 * x2 * x * z, c[3] += 6 * x2 * y2, c[4] += 12 * x2 * y * z;
    c[5] += 6 * x2 * z2, c[6] += 4 * x * y2 * y, c[7] += 12 * x * y2 * z, c[8] += 12 * x * y * z2, c[9] += 4 * x * z2 * z;
    c[10] += y2 * y2, c[11] += 4 * y2 * y * z, c[12] += 6 * y2 * z2, c[13] += 4 * y * z2 * z, c[14] += z2 * z2;
  }
  return sampling().quartic_to_sh.lazyProduct(c);  // inline product: Eigen would call its gemv kernel
}

SH9 sh4_rotate(const Mat3& r, const SH9& t) {
  const Sampling& s = sampling();
  Eigen::Matrix<double, kSamples, 1> f;
  for (int n = 0; n < kSamples; ++n) f(n) = sh4_basis(r.transpose() * s.dirs[n]).dot(t);
  return s.pinv9 * f;
}

Eigen::Matrix<double, 9, 3> sh4_tangents(const SH9& q) {
  const double s2 = std::sqrt(2.0), s35 = std::sqrt(3.5), s45 = std::sqrt(4.5), s10 = std::sqrt(10.0);
  Eigen::Matrix<double, 9, 3> l;
  l.col(0) << -s2 * q[7], -s2 * q[8] - s35 * q[6], -s35 * q[7] - s45 * q[5], -s45 * q[6] - s10 * q[4], s10 * q[3],
      s45 * q[2], s35 * q[1] + s45 * q[3], s2 * q[0] + s35 * q[2], s2 * q[1];
  l.col(1) << s2 * q[1], -s2 * q[0] + s35 * q[2], -s35 * q[1] + s45 * q[3], -s45 * q[2], -s10 * q[5],
      -s45 * q[6] + s10 * q[4], -s35 * q[7] + s45 * q[5], -s2 * q[8] + s35 * q[6], s2 * q[7];
  l.col(2) << 4 * q[8], 3 * q[7], 2 * q[6], q[5], 0, -q[3], -2 * q[2], -3 * q[1], -4 * q[0];
  return l;
}

Mat3 rotation_to_z(const Vec3& n) {
  // Columns (u, v, n) with u the normalized cross of n with the axis least aligned to it.
  const Vec3 a = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : std::abs(n.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ();
  const Vec3 u = a.cross(n).normalized();
  Mat3 r;
  r.col(0) = u;
  r.col(1) = n.cross(u);
  r.col(2) = n;
  return r;
}

Mat3 rotation_z(double a) {
  Mat3 r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}

Mat3 rotation_exp(const Vec3& w) {
  const double t = w.norm();
  Mat3 k;
  k << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  if (t < 1e-12) return Mat3::Identity() + k;
  return Mat3::Identity() + std::sin(t) / t * k + (1 - std::cos(t)) / (t * t) * k * k;
}

Mat3 sh4_project(const SH9& t_in, const Mat3* seed, ProjectionStats* stats) {
  const SH9 t = t_in.normalized();
  // Seeds of the reference implementation: I, 45 degrees about x, y, z, and about x then z.
  const double q45 = kPi / 4;
  const Mat3 rx = rotation_exp(Vec3(q45, 0, 0)), ry = rotation_exp(Vec3(0, q45, 0)), rz = rotation_z(q45);
  const Mat3 seeds[5] = {Mat3::Identity(), rx, ry, rz, rz * rx};
  Mat3 best = Mat3::Identity();
  double best_score = -2;
  auto consider = [&](const Mat3& r) {
    const double sc = t.dot(sh4_of_frame(r));
    if (sc > best_score) {
      best_score = sc;
      best = r;
    }
  };
  // A given seed (the previous frame of an iteration) is trusted alone: the fixed seeds only
  // matter for a cold start.
  if (seed) consider(*seed);
  else
    for (const Mat3& s : seeds) consider(s);

  // Newton on SO(3) with the exact Hessian H_ab = <t, L_a L_b q> (symmetrized) where it is
  // negative definite (near the optimum: 2-4 steps instead of ~12), else the Gauss-Newton
  // step (3/20) g (J^T J = (20/3) I for the tangents of any valid frame vector).
  Mat3 r = best;
  SH9 q = sh4_of_frame(r);
  double score = t.dot(q);
  int it = 0;
  bool converged = false;
  for (; it < 200; ++it) {
    const Eigen::Matrix<double, 9, 3> tq = sh4_tangents(q);
    const Vec3 g = tq.transpose() * t;
    if (g.norm() < 1e-10) {
      converged = true;
      break;
    }
    Mat3 h;
    for (int b = 0; b < 3; ++b) h.col(b) = sh4_tangents(tq.col(b)).transpose() * t;
    const Mat3 neg_h = -0.5 * (h + h.transpose());
    const Eigen::LLT<Mat3> llt(neg_h);
    const Vec3 gn = 0.15 * g;  // 3/20 * g
    Mat3 next = r;  // both set below; initialized for GCC's -Wmaybe-uninitialized at -O3
    SH9 qn = q;
    double sn = -2;
    if (llt.info() == Eigen::Success) {
      next = rotation_exp(llt.solve(g)) * r;
      qn = sh4_of_frame(next);
      sn = t.dot(qn);
    }
    if (!(sn > score)) {
      next = rotation_exp(gn) * r;
      qn = sh4_of_frame(next);
      sn = t.dot(qn);
    }
    if (sn <= score) {  // no more gain at double precision
      converged = true;
      break;
    }
    r = next;
    q = qn;
    score = sn;
  }
  // Re-orthonormalize against drift from the products of exponentials: one Newton step of the
  // polar decomposition, r <- r (3 I - r^T r) / 2, exact to second order in the drift (about
  // 1e-15 here), so it matches an SVD at a fraction of its cost.
  r = 0.5 * r * (3 * Mat3::Identity() - r.transpose() * r);
  if (stats) {
    stats->iterations = it;
    stats->converged = converged;
  }
  return r;
}

Mat3 sh4_project_with_normal(const SH9& t, const Vec3& n) {
  const Mat3 rn = rotation_to_z(n);
  const SH9 tl = sh4_rotate(rn.transpose(), t);
  const double theta = 0.25 * std::atan2(tl[0], tl[8]);
  return rn * rotation_z(theta);
}

}  // namespace hexflow::kernels
