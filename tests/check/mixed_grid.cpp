#include "mixed_grid.h"

#include "hexflow/engine/cell_tables.h"

namespace hexflow::test {

void add_cube(HexDomMesh& m, const Hex& c, CubeFill fill) {
  switch (fill) {
    case CubeFill::Hex:
      m.hexes.push_back(c);
      return;
    case CubeFill::Prisms:
      // Split by the plane through corners 0, 2, 6, 4; each wedge's first triangle faces away
      // from its second (VTK order).
      m.prisms.push_back({c[0], c[2], c[1], c[4], c[6], c[5]});
      m.prisms.push_back({c[0], c[3], c[2], c[4], c[7], c[6]});
      return;
    case CubeFill::Pyramids: {
      const auto apex = static_cast<index_t>(m.points.size());
      m.points.push_back((m.points[c[0]] + m.points[c[6]]) / 2);
      // Base: a hex face turned inwards, so that its right-hand normal points at the centre.
      for (const CellFace& f : cell_info(CellType::Hex).faces)
        m.pyramids.push_back({c[f.v[0]], c[f.v[3]], c[f.v[2]], c[f.v[1]], apex});
      return;
    }
    case CubeFill::Tets: {
      // The Kuhn tets around the diagonal 0-6, positive in the unit cube.
      const int kuhn[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
      for (const auto& t : kuhn) m.tets.push_back({c[t[0]], c[t[1]], c[t[2]], c[t[3]]});
      return;
    }
  }
}

}  // namespace hexflow::test
