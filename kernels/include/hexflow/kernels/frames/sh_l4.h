/// Frames as L4 spherical harmonics (Ray, Sokolov, Levy 2016; ../shared/docs/algorithms.md §1):
/// a frame Q is the degree-4 part of f_Q(v) = sum_a (Q_a . v)^4 in the orthonormal real basis
/// Y_4m, m = -4..4 (index k = m + 4). Every valid frame vector has unit norm.
#pragma once
#include <Eigen/Core>

#include "hexflow/engine/geometry.h"

namespace hexflow::kernels {

using SH9 = Eigen::Matrix<double, 9, 1>;
using Mat3 = Eigen::Matrix3d;

/// The basis Y_k at a unit direction v.
SH9 sh4_basis(const Vec3& v);
/// q_ref = q(I) = (0,0,0,0, sqrt(7/12), 0,0,0, sqrt(5/12)).
SH9 sh4_reference();
/// q(Q) = D(Q) q_ref for a rotation Q (columns = frame axes). Exact (sampled fit).
SH9 sh4_of_frame(const Mat3& q);
/// D(R) t for any coefficient vector t: (D(R) f)(v) = f(R^T v). Exact (sampled fit).
SH9 sh4_rotate(const Mat3& r, const SH9& t);
/// The tangent vectors L_x q, L_y q, L_z q of the rotation action (columns).
Eigen::Matrix<double, 9, 3> sh4_tangents(const SH9& q);

/// A rotation R with R e_z = n (n unit); deterministic.
Mat3 rotation_to_z(const Vec3& n);
/// Rotation about z by angle a.
Mat3 rotation_z(double a);
/// exp([w]x) by Rodrigues' formula.
Mat3 rotation_exp(const Vec3& w);

struct ProjectionStats {
  int iterations = 0;
  bool converged = true;
};

/// The frame R maximizing <t / |t|, q(R)>: Gauss-Newton on SO(3) from `seed` when given (a
/// warm start), else from the best of five fixed seeds. Deterministic. t must be nonzero.
Mat3 sh4_project(const SH9& t, const Mat3* seed = nullptr, ProjectionStats* stats = nullptr);
/// The frame with one axis exactly n (unit) closest to t: closed form, Q = R_n Rz(theta).
Mat3 sh4_project_with_normal(const SH9& t, const Vec3& n);

}  // namespace hexflow::kernels
