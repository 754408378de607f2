// detail: shape measures shared by the matcher and the statistics.
#pragma once
#include <span>

#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::kernels::detail {

/// Largest |angle - 90 deg| over the 4 corners of quad (a,b,c,d), in radians.
double max_corner_deviation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Angle between the outward normals of the quad's two triangles (0 when planar), the quad split
/// by diagonal v0-v2 (diagonal == 0) or v1-v3 (diagonal == 1).
double quad_bend(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int diagonal);

/// The paper's per-quad term: angle(n1, n2)^2 + 1/4 sum_c (angle_c - pi/2)^2, the quad split by
/// diagonal v0-v2 (diagonal == 0) or v1-v3 (diagonal == 1). 0 for a planar rectangle.
double quad_error(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int diagonal);

}  // namespace hexflow::kernels::detail
