/// Geometric primitives used everywhere: one place for each (volume, orientation, boxes, lengths).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <array>
#include <span>

#include "hexflow/engine/index.h"

namespace hexflow {

using Vec3 = Eigen::Vector3d;
using Tet = std::array<index_t, 4>;
using Tri = std::array<index_t, 3>;

/// Signed volume of (a,b,c,d): det(b-a, c-a, d-a) / 6, positive for a positively oriented tet.
double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Exact sign of det(b-a, c-a, d-a): +1, -1, or 0 only for exactly coplanar points. A
/// floating-point filter decides almost every case; the rest is evaluated exactly with
/// expansion arithmetic (Shewchuk 1997).
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// The exact evaluation alone (slow; for tests and the filter's fallback).
int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Area vector (b-a) x (c-a) / 2: its direction is the right-hand normal of (a,b,c).
Vec3 triangle_area_vector(const Vec3& a, const Vec3& b, const Vec3& c);

/// Axis-aligned bounding box; empty() until a point is added.
struct BoundingBox {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const { return !(min.x() <= max.x()); }
  void extend(const Vec3& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
  void extend(const BoundingBox& b) { min = min.cwiseMin(b.min); max = max.cwiseMax(b.max); }
  Vec3 extent() const { return empty() ? Vec3::Zero() : Vec3(max - min); }
  double diagonal() const { return extent().norm(); }
  bool contains(const Vec3& p) const { return (p.array() >= min.array()).all() && (p.array() <= max.array()).all(); }
};

/// Largest coordinate magnitude hexflow accepts: beyond it products of coordinate differences
/// can overflow and the exact predicates would no longer be exact.
inline constexpr double kMaxCoordinate = 1e100;
/// Index of the first point with a coordinate of magnitude > kMaxCoordinate (or not finite),
/// or points.size() if there is none.
std::size_t first_out_of_range(std::span<const Vec3> points);

/// Bounding box of a point array (parallel, deterministic).
BoundingBox bounding_box(std::span<const Vec3> points);

/// A translation that brings a part far from the origin next to it: per axis, the bounding
/// box's centre where that is at least twice the box's extent from 0 (then every p - origin is
/// exact, Sterbenz's lemma), else 0. Computing near the origin keeps the digits that a part at
/// 1e6 spends on its position (a cylinder of radius 1 there lost its border).
Vec3 local_origin(std::span<const Vec3> points);

/// points[i] += by (parallel).
void translate(std::span<Vec3> points, const Vec3& by);

}  // namespace hexflow
