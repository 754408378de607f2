// Test helper: two surfaces as one (the second's vertex ids shifted past the first's).
#pragma once
#include "hexflow/engine/surface_mesh.h"

namespace hexflow::test {

inline TriSurface join_surfaces(const TriSurface& a, const TriSurface& b) {
  TriSurface s = a;
  const index_t n = a.num_vertices();
  s.points.insert(s.points.end(), b.points.begin(), b.points.end());
  for (Tri t : b.tris) s.tris.push_back({t[0] + n, t[1] + n, t[2] + n});
  return s;
}

}  // namespace hexflow::test
