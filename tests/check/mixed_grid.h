// Conforming mixed meshes of a grid of unit cubes: each cube a hex, two prisms, six pyramids
// around its centre, or the six Kuhn tets of its 0-6 diagonal (which agree on shared faces with
// the prisms' split); the counts the check must find are known by construction.
#pragma once
#include <cstdint>

#include "hexflow/engine/hexdom_mesh.h"

namespace hexflow::test {

enum class CubeFill : std::uint8_t { Hex, Prisms, Pyramids, Tets };

/// n x n x n cubes; fill(i, j, k) picks each cube's cells.
template <class F>
HexDomMesh make_mixed_grid(int n, F&& fill);

/// Appends one cube (corner ids in VTK hex order) filled as asked; pyramids add a centre point.
void add_cube(HexDomMesh& m, const Hex& corners, CubeFill fill);

inline index_t grid_vertex(int n, int i, int j, int k) {
  return static_cast<index_t>(i + (n + 1) * (j + (n + 1) * k));
}

template <class F>
HexDomMesh make_mixed_grid(int n, F&& fill) {
  HexDomMesh m;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.points.emplace_back(i, j, k);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Hex c = {grid_vertex(n, i, j, k),         grid_vertex(n, i + 1, j, k),
                       grid_vertex(n, i + 1, j + 1, k), grid_vertex(n, i, j + 1, k),
                       grid_vertex(n, i, j, k + 1),     grid_vertex(n, i + 1, j, k + 1),
                       grid_vertex(n, i + 1, j + 1, k + 1), grid_vertex(n, i, j + 1, k + 1)};
        add_cube(m, c, fill(i, j, k));
      }
  return m;
}

}  // namespace hexflow::test
