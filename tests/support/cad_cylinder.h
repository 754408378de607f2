// A cylinder as CAD exporters triangulate it: each side quad split into two long triangles, the
// caps fanned from one rim vertex (no centre vertex), so most triangles are long and thin and
// the average edge is about the radius.
#pragma once
#include <cmath>
#include <numbers>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow::test {

inline TriSurface cad_cylinder(int sides, double radius, double length) {
  TriSurface s;
  for (double z : {0.0, length})
    for (int k = 0; k < sides; ++k) {
      const double a = 2 * std::numbers::pi * k / sides;
      s.points.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
    }
  const auto n = static_cast<index_t>(sides);
  for (index_t k = 0; k < n; ++k) {
    const index_t a = k, b = (k + 1) % n, c = a + n, d = b + n;
    s.tris.push_back({a, b, d});
    s.tris.push_back({a, d, c});
  }
  for (index_t k = 1; k + 1 < n; ++k) {
    s.tris.push_back({0, k + 1, k});          // bottom, facing -z
    s.tris.push_back({n, n + k, n + k + 1});  // top, facing +z
  }
  return s;
}

}  // namespace hexflow::test
