#include "hexflow/engine/geometry.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <array>
#include <cmath>
#include <limits>

#include "detail/expansion.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  using namespace detail;
  std::array<Expansion<2>, 3> u, v, w;
  for (std::size_t k = 0; k < 3; ++k) {
    u[k] = difference(b[k], a[k]);
    v[k] = difference(c[k], a[k]);
    w[k] = difference(d[k], a[k]);
  }
  // The cofactor (i, j): v_i w_j - v_j w_i, at most 16 components.
  auto minor = [&](std::size_t i, std::size_t j, Expansion<16>& m) {
    Expansion<8> t;
    multiply(v[i], w[j], m);
    multiply(v[j], w[i], t);
    negate(t);
    add(m, t);
  };
  // det = u_0 M_12 - u_1 M_02 + u_2 M_01, at most 3 x 64 components.
  Expansion<192> det;
  Expansion<16> m;
  Expansion<64> t;
  const std::size_t rows[3][2] = {{1, 2}, {0, 2}, {0, 1}};
  for (std::size_t k = 0; k < 3; ++k) {
    minor(rows[k][0], rows[k][1], m);
    multiply(u[k], m, t);
    if (k == 1) negate(t);
    add(det, t);
  }
  return sign(det);
}

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double det = u.dot(v.cross(w));
  // Static error bound of the 3x3 determinant in double precision (after the subtractions,
  // which are exact to within one ulp of each difference): 8 eps * permanent is conservative.
  const double permanent = (std::abs(u.x()) * (std::abs(v.y() * w.z()) + std::abs(v.z() * w.y())) +
                            std::abs(u.y()) * (std::abs(v.x() * w.z()) + std::abs(v.z() * w.x())) +
                            std::abs(u.z()) * (std::abs(v.x() * w.y()) + std::abs(v.y() * w.x())));
  const double bound = 8.0 * std::numeric_limits<double>::epsilon() * permanent;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return orient3d_exact(a, b, c, d);
}

Vec3 triangle_area_vector(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a); }

std::size_t first_out_of_range(std::span<const Vec3> points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!(points[i].cwiseAbs().maxCoeff() <= kMaxCoordinate)) return i;
  return points.size();
}

BoundingBox bounding_box(std::span<const Vec3> points) {
  // min/max are exact but not order-independent for -0.0 vs +0.0: a deterministic split keeps
  // even the sign of a zero the same at any thread count.
  return oneapi::tbb::parallel_deterministic_reduce(
      oneapi::tbb::blocked_range<std::size_t>(0, points.size(), kGrainCheap), BoundingBox{},
      [&](const oneapi::tbb::blocked_range<std::size_t>& r, BoundingBox box) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) box.extend(points[i]);
        return box;
      },
      [](BoundingBox a, const BoundingBox& b) {
        a.extend(b);
        return a;
      });
}

Vec3 local_origin(std::span<const Vec3> points) {
  Vec3 origin = Vec3::Zero();
  if (points.empty()) return origin;
  const BoundingBox box = bounding_box(points);
  for (int d = 0; d < 3; ++d) {
    const double centre = 0.5 * (box.min[d] + box.max[d]), extent = box.max[d] - box.min[d];
    // |p - c| <= extent / 2 <= |c| / 4: p lies within [c / 2, 2 c], where p - c is exact.
    if (std::isfinite(centre) && std::abs(centre) >= 2 * extent) origin[d] = centre;
  }
  return origin;
}

void translate(std::span<Vec3> points, const Vec3& by) {
  if (by == Vec3::Zero()) return;
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, points.size(), kGrainCheap),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i) points[i] += by;
                            });
}

}  // namespace hexflow
