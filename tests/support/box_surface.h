// An axis-aligned box as the 12 outward triangles a CAD exporter writes for it.
#pragma once
#include "hexflow/engine/surface_mesh.h"

namespace hexflow::test {

inline TriSurface box_surface(const Vec3& lo, const Vec3& hi) {
  TriSurface s;
  for (int k = 0; k < 8; ++k)
    s.points.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  // Each face as two triangles, counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.tris.push_back({index_t(q[0]), index_t(q[1]), index_t(q[2])});
    s.tris.push_back({index_t(q[0]), index_t(q[2]), index_t(q[3])});
  }
  return s;
}

}  // namespace hexflow::test
