// detail: shape measures shared by the matcher and the statistics.
#pragma once
#include <array>
#include <span>

#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::kernels::detail {

/// The 4 corner angles of quad (a,b,c,d), in radians; pi for a degenerate corner (the worst).
std::array<double, 4> quad_corner_angles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Largest |angle - 90 deg| over the corner angles of a quad.
double max_corner_deviation(const std::array<double, 4>& angles);

/// Angle between the outward normals of the quad's two triangles (0 when planar), the quad split
/// by diagonal v0-v2 (diagonal == 0) or v1-v3 (diagonal == 1).
double quad_bend(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int diagonal);

/// The paper's per-quad term from the quad's corner angles and its bend along the diagonal that
/// splits it: bend^2 + 1/4 sum_c (angle_c - pi/2)^2. 0 for a planar rectangle.
double quad_error(const std::array<double, 4>& angles, double bend);

}  // namespace hexflow::kernels::detail
