/// Analytic signed distance functions and their CSG combinations (negative inside). Private to
/// hexflow_datasets: the parts of csg_parts.cpp are trees of these nodes, sampled on a voxel
/// narrow band by level_set_surface.cpp.
///
/// Every node is 1-Lipschitz (exact distances for the primitives; min/max for union,
/// intersection, difference are lower bounds of the true distance away from the surface and
/// exact on it). The sampler relies on that to skip whole voxel blocks far from the surface.
#pragma once
#include <memory>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow::datasets::csg {

class Sdf {
 public:
  virtual ~Sdf() = default;
  virtual double eval(const Vec3& p) const = 0;
};
using SdfPtr = std::shared_ptr<const Sdf>;

/// Axis-aligned box [lo, hi]; with radius r > 0 every edge and corner is rounded by r (the box
/// shrunk by r, then offset by r: the exact morphological opening of the box by a ball).
SdfPtr box(const Vec3& lo, const Vec3& hi, double rounding = 0);
/// Capped cylinder of radius r around the line through `center` along coordinate `axis`
/// (0 x, 1 y, 2 z), for axis coordinate in [t0, t1].
SdfPtr cylinder(int axis, const Vec3& center, double r, double t0, double t1);
SdfPtr sphere(const Vec3& center, double r);
/// Torus around coordinate `axis` through `center`: major radius R, minor radius r.
SdfPtr torus(int axis, const Vec3& center, double major, double minor);
/// Half-space {p : n.p <= offset}, n normalized here.
SdfPtr half_space(const Vec3& normal, double offset);
/// Prism of the rounded rectangle [lo, hi] (in x, y; corner radius r) for z in [lo.z, hi.z].
SdfPtr rounded_rect_prism(const Vec3& lo, const Vec3& hi, double r);

SdfPtr unite(std::vector<SdfPtr> parts);
SdfPtr intersect(std::vector<SdfPtr> parts);
/// a minus the union of `holes`.
SdfPtr subtract(SdfPtr a, std::vector<SdfPtr> holes);

}  // namespace hexflow::datasets::csg
