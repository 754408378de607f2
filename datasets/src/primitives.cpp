#include "hexflow/datasets/primitives.h"

#include <cmath>
#include <numbers>

#include "hexflow/engine/errors.h"

namespace hexflow::datasets {

namespace {
constexpr double kPi = std::numbers::pi;

index_t sides_for(double radius, double h) {
  const auto n = static_cast<index_t>(std::ceil(2 * kPi * radius / h / 4 - 1e-9));
  return 4 * std::max<index_t>(n, 2);
}

struct Builder {
  TriSurface s;
  index_t add(const Vec3& p) {
    s.points.push_back(p);
    return static_cast<index_t>(s.points.size() - 1);
  }
  // Triangle oriented so that its normal has a positive component along `out`.
  void tri(index_t a, index_t b, index_t c, const Vec3& out) {
    const Vec3 n = triangle_area_vector(s.points[a], s.points[b], s.points[c]);
    if (n.dot(out) >= 0) s.tris.push_back({a, b, c});
    else s.tris.push_back({a, c, b});
  }
};

std::vector<index_t> ring(Builder& b, double r, index_t n, double z, double phase) {
  std::vector<index_t> ids(n);
  for (index_t i = 0; i < n; ++i) {
    const double a = phase + 2 * kPi * i / n;
    ids[i] = b.add(Vec3(r * std::cos(a), r * std::sin(a), z));
  }
  return ids;
}

// Triangulates the annulus between two closed rings (angles increasing) by merging them by angle.
void zip(Builder& b, const std::vector<index_t>& p, double pa, const std::vector<index_t>& q, double qa,
         const Vec3& out) {
  const std::size_t np = p.size(), nq = q.size();
  std::size_t i = 0, j = 0;
  while (i < np || j < nq) {
    const double next_p = pa + 2 * kPi * double(i + 1) / double(np), next_q = qa + 2 * kPi * double(j + 1) / double(nq);
    if (j == nq || (i < np && next_p <= next_q)) {
      b.tri(p[i % np], p[(i + 1) % np], q[j % nq], out);
      ++i;
    } else {
      b.tri(p[i % np], q[(j + 1) % nq], q[j % nq], out);
      ++j;
    }
  }
}

// A cap at height z between radius r_in (0: a full disc) and r_out, fanned to `outer`.
void cap(Builder& b, const std::vector<index_t>& outer, double r_out, const std::vector<index_t>* inner, double r_in,
         double z, double h, const Vec3& out) {
  const index_t n = static_cast<index_t>(outer.size());
  const auto rings = static_cast<index_t>(std::max(1.0, std::round((r_out - r_in) / h)));
  std::vector<index_t> prev = outer;
  double prev_phase = 0;
  for (index_t k = 1; k < rings; ++k) {
    const double r = r_out - (r_out - r_in) * k / rings;
    const index_t nk = std::max<index_t>(4, 4 * static_cast<index_t>(std::round(n * r / r_out / 4)));
    const double phase = (k % 2) * kPi / nk;  // stagger rings for better triangles
    const auto cur = ring(b, r, nk, z, phase);
    zip(b, prev, prev_phase, cur, phase, out);
    prev = cur;
    prev_phase = phase;
  }
  if (inner) {
    zip(b, prev, prev_phase, *inner, 0, out);
  } else {
    const index_t centre = b.add(Vec3(0, 0, z));
    for (std::size_t i = 0; i < prev.size(); ++i) b.tri(prev[i], prev[(i + 1) % prev.size()], centre, out);
  }
}

// The side wall between two rings at consecutive heights; `out` is +1 outward, -1 for a hole.
void wall(Builder& b, const std::vector<index_t>& lo, const std::vector<index_t>& hi, double sign) {
  const std::size_t n = lo.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = (i + 1) % n;
    const Vec3 mid = 0.25 * (b.s.points[lo[i]] + b.s.points[lo[k]] + b.s.points[hi[i]] + b.s.points[hi[k]]);
    const Vec3 out = sign * Vec3(mid.x(), mid.y(), 0);
    b.tri(lo[i], lo[k], hi[k], out);
    b.tri(lo[i], hi[k], hi[i], out);
  }
}
}  // namespace

TriSurface cylinder_surface(const CylinderSpec& c, double h) {
  if (!(c.radius > 0) || !(c.height > 0) || !(h > 0) || c.inner_radius < 0 || c.inner_radius >= c.radius)
    throw UsageError("cylinder: radius, height and size must be positive, the inner radius below the radius");
  Builder b;
  const index_t n = sides_for(c.radius, h);
  const auto layers = static_cast<index_t>(std::max(1.0, std::ceil(c.height / h - 1e-9)));
  const bool tube = c.inner_radius > 0;
  const index_t ni = tube ? sides_for(c.inner_radius, h) : 0;
  std::vector<std::vector<index_t>> outer(layers + 1), inner(tube ? layers + 1 : 0);
  for (index_t j = 0; j <= layers; ++j) {
    const double z = c.height * j / layers;
    outer[j] = ring(b, c.radius, n, z, 0);
    if (tube) inner[j] = ring(b, c.inner_radius, ni, z, 0);
  }
  for (index_t j = 0; j < layers; ++j) {
    wall(b, outer[j], outer[j + 1], 1);
    if (tube) wall(b, inner[j], inner[j + 1], -1);
  }
  cap(b, outer[0], c.radius, tube ? &inner[0] : nullptr, c.inner_radius, 0, h, Vec3(0, 0, -1));
  cap(b, outer[layers], c.radius, tube ? &inner[layers] : nullptr, c.inner_radius, c.height, h, Vec3(0, 0, 1));
  return b.s;
}

FacetedMeasures cylinder_measures(const CylinderSpec& c, double h) {
  auto polygon = [&](double r) {
    const double n = sides_for(r, h);
    return std::pair{0.5 * n * r * r * std::sin(2 * kPi / n), 2 * n * r * std::sin(kPi / n)};  // area, perimeter
  };
  auto [a_out, p_out] = polygon(c.radius);
  double a = a_out, p = p_out;
  if (c.inner_radius > 0) {
    auto [a_in, p_in] = polygon(c.inner_radius);
    a -= a_in;
    p += p_in;
  }
  return {a * c.height, 2 * a + p * c.height};
}

}  // namespace hexflow::datasets
