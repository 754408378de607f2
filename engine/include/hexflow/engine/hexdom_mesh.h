/// HexDomMesh: the hex-dominant result, one flat array per cell type, in VTK vertex order.
#pragma once
#include <array>
#include <vector>

#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow {

using Hex = std::array<index_t, 8>;
using Prism = std::array<index_t, 6>;
using Pyramid = std::array<index_t, 5>;

/// Mixed mesh of hexahedra, prisms, pyramids and tetrahedra sharing one point array.
/// Vertex orders are hexflow's (VTK's): see cell_tables.h.
struct HexDomMesh {
  std::vector<Vec3> points;
  std::vector<Hex> hexes;
  std::vector<Prism> prisms;
  std::vector<Pyramid> pyramids;
  std::vector<Tet> tets;

  index_t num_vertices() const { return static_cast<index_t>(points.size()); }
  std::size_t num_cells() const { return hexes.size() + prisms.size() + pyramids.size() + tets.size(); }
  std::size_t num_cells(CellType type) const;
  /// Vertex ids of cell i of a type (a view into the flat array).
  std::span<const index_t> cell(CellType type, std::size_t i) const;
};

/// A tet-only HexDomMesh (copies the arrays).
HexDomMesh to_hexdom(const TetMesh& mesh);
/// The tets of a HexDomMesh as a TetMesh; throws GeometryError if it holds other cells.
TetMesh to_tet_mesh(const HexDomMesh& mesh);

/// Vertices referenced by no cell of any type (ids out of range are ignored).
std::size_t count_unreferenced_vertices(const HexDomMesh& mesh);

/// Mean length of the unique edges of all cells.
double average_edge_length(const HexDomMesh& mesh);

/// Volume census of a mixed mesh.
struct CellVolumeCensus {
  std::size_t nonpositive = 0;  ///< cells whose volume is <= 0
  CellType first_type = CellType::Tet;
  std::size_t first_index = 0;
  double total_volume = 0;
};
CellVolumeCensus census_cell_volumes(const HexDomMesh& mesh);

}  // namespace hexflow
