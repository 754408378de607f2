#include "hexflow/engine/hexdom_mesh.h"

#include <oneapi/tbb/parallel_reduce.h>

#include <algorithm>

#include <oneapi/tbb/parallel_sort.h>

#include "detail/edge_keys.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

std::size_t HexDomMesh::num_cells(CellType type) const {
  switch (type) {
    case CellType::Hex: return hexes.size();
    case CellType::Prism: return prisms.size();
    case CellType::Pyramid: return pyramids.size();
    case CellType::Tet: return tets.size();
  }
  return 0;
}

std::span<const index_t> HexDomMesh::cell(CellType type, std::size_t i) const {
  switch (type) {
    case CellType::Hex: return hexes[i];
    case CellType::Prism: return prisms[i];
    case CellType::Pyramid: return pyramids[i];
    case CellType::Tet: return tets[i];
  }
  return {};
}

HexDomMesh to_hexdom(const TetMesh& mesh) {
  HexDomMesh h;
  h.points = mesh.points;
  h.tets = mesh.tets;
  return h;
}

TetMesh to_tet_mesh(const HexDomMesh& mesh) {
  if (!mesh.hexes.empty() || !mesh.prisms.empty() || !mesh.pyramids.empty())
    throw GeometryError("the mesh holds hexahedra, prisms or pyramids; a tetrahedral mesh is needed");
  TetMesh t;
  t.points = mesh.points;
  t.tets = mesh.tets;
  return t;
}

std::size_t count_unreferenced_vertices(const HexDomMesh& mesh) {
  std::vector<std::uint8_t> used(mesh.points.size(), 0);
  for (CellType type : kAllCellTypes)
    for (std::size_t i = 0; i < mesh.num_cells(type); ++i)
      for (index_t v : mesh.cell(type, i))
        if (v < used.size()) used[v] = 1;  // out-of-range ids are the caller's to report
  return static_cast<std::size_t>(std::count(used.begin(), used.end(), std::uint8_t{0}));
}

double average_edge_length(const HexDomMesh& mesh) {
  std::vector<std::uint64_t> keys;
  for (CellType type : kAllCellTypes) {
    const CellInfo& info = cell_info(type);
    for (std::size_t i = 0; i < mesh.num_cells(type); ++i) {
      const auto c = mesh.cell(type, i);
      for (const auto& e : info.edges) keys.push_back(detail::edge_key(c[e[0]], c[e[1]]));
    }
  }
  oneapi::tbb::parallel_sort(keys.begin(), keys.end());
  return detail::mean_unique_edge_length(keys, mesh.points);
}

CellVolumeCensus census_cell_volumes(const HexDomMesh& mesh) {
  CellVolumeCensus census;
  // Types in a fixed order, each summed deterministically.
  for (CellType type : kAllCellTypes) {
    const std::size_t n = mesh.num_cells(type);
    auto vol = [&](std::size_t i) { return cell_volume(type, mesh.points, mesh.cell(type, i)); };
    census.total_volume += deterministic_sum(n, 0.0, vol);
    const std::size_t bad = deterministic_sum(n, std::size_t{0}, [&](std::size_t i) -> std::size_t { return vol(i) <= 0; });
    if (bad && census.nonpositive == 0) {
      std::size_t i = 0;
      while (vol(i) > 0) ++i;
      census.first_type = type;
      census.first_index = i;
    }
    census.nonpositive += bad;
  }
  return census;
}

}  // namespace hexflow
