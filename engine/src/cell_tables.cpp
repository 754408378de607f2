#include "hexflow/engine/cell_tables.h"

#include "hexflow/engine/errors.h"

namespace hexflow {

namespace {
using Edge = std::array<std::uint8_t, 2>;

constexpr CellFace kTetFaces[] = {{3, {1, 2, 3, 0}}, {3, {0, 3, 2, 0}}, {3, {0, 1, 3, 0}}, {3, {0, 2, 1, 0}}};
constexpr Edge kTetEdgeList[] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
constexpr std::uint8_t kTetToGmsh[] = {0, 1, 2, 3};

constexpr CellFace kHexFaces[] = {{4, {0, 3, 2, 1}}, {4, {4, 5, 6, 7}}, {4, {0, 1, 5, 4}},
                                  {4, {1, 2, 6, 5}}, {4, {2, 3, 7, 6}}, {4, {3, 0, 4, 7}}};
constexpr Edge kHexEdges[] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                              {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
constexpr std::uint8_t kHexToGmsh[] = {0, 1, 2, 3, 4, 5, 6, 7};

constexpr CellFace kPrismFaces[] = {{3, {0, 1, 2, 0}}, {3, {3, 5, 4, 0}}, {4, {0, 2, 5, 3}},
                                    {4, {0, 3, 4, 1}}, {4, {1, 4, 5, 2}}};
constexpr Edge kPrismEdges[] = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}};
constexpr std::uint8_t kPrismToGmsh[] = {0, 2, 1, 3, 5, 4};

constexpr CellFace kPyramidFaces[] = {{4, {0, 3, 2, 1}}, {3, {0, 1, 4, 0}}, {3, {1, 2, 4, 0}},
                                      {3, {2, 3, 4, 0}}, {3, {3, 0, 4, 0}}};
constexpr Edge kPyramidEdges[] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {1, 4}, {2, 4}, {3, 4}};
constexpr std::uint8_t kPyramidToGmsh[] = {0, 1, 2, 3, 4};

const CellInfo kInfo[] = {
    {"tetrahedron", 4, kTetFaces, kTetEdgeList, kTetToGmsh, 10, 4},
    {"hexahedron", 8, kHexFaces, kHexEdges, kHexToGmsh, 12, 5},
    {"prism", 6, kPrismFaces, kPrismEdges, kPrismToGmsh, 13, 6},
    {"pyramid", 5, kPyramidFaces, kPyramidEdges, kPyramidToGmsh, 14, 7},
};
}  // namespace

const CellInfo& cell_info(CellType type) { return kInfo[static_cast<int>(type)]; }

double cell_volume(CellType type, std::span<const Vec3> points, std::span<const index_t> verts) {
  const CellInfo& info = cell_info(type);
  HEXFLOW_ASSERT(verts.size() == info.num_vertices);
  const Vec3 o = points[verts[0]];  // origin at a corner keeps the terms small
  double six_v = 0;
  auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) { six_v += (a - o).dot((b - o).cross(c - o)); };
  for (const CellFace& f : info.faces) {
    if (f.size == 3) {
      add(points[verts[f.v[0]]], points[verts[f.v[1]]], points[verts[f.v[2]]]);
      continue;
    }
    // The fan's four tets share the apex c, and the sum over a closed polygon of
    // (v_k - o) x (v_k+1 - o) is twice its vector area, (v2 - v0) x (v3 - v1) for a quad: one
    // triple product instead of four (the matcher validates millions of candidate cells).
    const Vec3& a = points[verts[f.v[0]]];
    const Vec3& b = points[verts[f.v[1]]];
    const Vec3& c = points[verts[f.v[2]]];
    const Vec3& d = points[verts[f.v[3]]];
    const Vec3 m = 0.25 * ((a - o) + (b - o) + (c - o) + (d - o));
    six_v += m.dot((c - a).cross(d - b));
  }
  return six_v / 6.0;
}

}  // namespace hexflow
