#include "check/cell_corners.h"

#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow::kernels::detail {

namespace {

// The reference shapes of cell_tables.h (VTK orders).
std::span<const Vec3> reference_points(CellType type) {
  static const std::array<Vec3, 4> tet = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  static const std::array<Vec3, 8> hex = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0),
                                          Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 1, 1), Vec3(0, 1, 1)};
  static const std::array<Vec3, 6> prism = {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0),
                                            Vec3(0, 0, 1), Vec3(0, 1, 1), Vec3(1, 0, 1)};
  static const std::array<Vec3, 5> pyramid = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0),
                                              Vec3(0.5, 0.5, 1)};
  switch (type) {
    case CellType::Tet: return tet;
    case CellType::Hex: return hex;
    case CellType::Prism: return prism;
    case CellType::Pyramid: return pyramid;
  }
  return {};
}

// Derived from the edge tables so that they cannot disagree with cell_tables.h.
std::vector<CornerTet> derive(CellType type) {
  if (type == CellType::Tet) return {{0, 1, 2, 3}};
  const CellInfo& info = cell_info(type);
  const auto ref = reference_points(type);
  std::vector<CornerTet> out;
  for (std::uint8_t c = 0; c < info.num_vertices; ++c) {
    std::vector<std::uint8_t> nb;
    for (const auto& e : info.edges) {
      if (e[0] == c) nb.push_back(e[1]);
      if (e[1] == c) nb.push_back(e[0]);
    }
    if (nb.size() != 3) continue;  // the pyramid's apex
    CornerTet t = {c, nb[0], nb[1], nb[2]};
    const double det = (ref[t[1]] - ref[c]).dot((ref[t[2]] - ref[c]).cross(ref[t[3]] - ref[c]));
    if (det < 0) std::swap(t[2], t[3]);
    out.push_back(t);
  }
  return out;
}

}  // namespace

std::span<const CornerTet> corner_tets(CellType type) {
  static const std::array<std::vector<CornerTet>, 4> tables = {derive(CellType::Tet), derive(CellType::Hex),
                                                               derive(CellType::Prism), derive(CellType::Pyramid)};
  return tables[static_cast<std::size_t>(type)];
}

}  // namespace hexflow::kernels::detail
