#include "hexflow/engine/hexdom_boundary.h"

#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>

namespace hexflow {

namespace {

// One cell face: its sorted vertex set (triangles padded with kInvalid), then where it is.
struct Face {
  std::array<index_t, 4> key;
  std::array<index_t, 4> v;  // in the cell's outward order
  std::uint8_t size;
  std::uint64_t order;       // cell number x 8 + local face: the deterministic output order
};

// Sorted by hand: std::sort on the first 3 of 4 entries trips GCC 12's -Warray-bounds.
std::array<index_t, 4> sorted_key(const std::array<index_t, 4>& v, int size) {
  std::array<index_t, 4> k = v;
  if (size == 3) k[3] = kInvalid;
  for (int i = 1; i < size; ++i)
    for (int j = i; j > 0 && k[static_cast<std::size_t>(j)] < k[static_cast<std::size_t>(j - 1)]; --j)
      std::swap(k[static_cast<std::size_t>(j)], k[static_cast<std::size_t>(j - 1)]);
  return k;
}

}  // namespace

TriSurface hexdom_boundary_surface(const HexDomMesh& mesh) {
  std::vector<Face> faces;
  std::uint64_t cell = 0;
  for (CellType type : kAllCellTypes)
    for (std::size_t i = 0; i < mesh.num_cells(type); ++i, ++cell) {
      const auto verts = mesh.cell(type, i);
      const auto& info = cell_info(type);
      for (std::size_t lf = 0; lf < info.faces.size(); ++lf) {
        const CellFace& f = info.faces[lf];
        Face out{};
        for (int k = 0; k < f.size; ++k) out.v[static_cast<std::size_t>(k)] = verts[f.v[static_cast<std::size_t>(k)]];
        if (f.size == 3) out.v[3] = kInvalid;
        out.size = f.size;
        out.key = sorted_key(out.v, f.size);
        out.order = cell * 8 + lf;
        faces.push_back(out);
      }
    }
  oneapi::tbb::parallel_sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.key != b.key ? a.key < b.key : a.order < b.order;
  });
  // Faces whose key occurs once are unmatched; a quad among them is still inside when both
  // halves of one of its diagonals are unmatched triangles.
  std::vector<std::uint8_t> single(faces.size(), 0);
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i == 1) single[i] = 1;
    i = j;
  }
  auto find_single_tri = [&](index_t a, index_t b, index_t c) -> std::size_t {
    Face probe{};
    probe.key = sorted_key({a, b, c, kInvalid}, 3);
    const auto it = std::lower_bound(faces.begin(), faces.end(), probe,
                                     [](const Face& x, const Face& y) { return x.key < y.key; });
    const std::size_t k = static_cast<std::size_t>(it - faces.begin());
    return k < faces.size() && faces[k].key == probe.key && single[k] ? k : faces.size();
  };
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (!single[i] || faces[i].size != 4) continue;
    const auto& v = faces[i].v;
    for (int d = 0; d < 2; ++d) {
      const std::size_t h0 = find_single_tri(v[d], v[d + 1], v[d + 2]);
      const std::size_t h1 = find_single_tri(v[d], v[d + 2], v[(d + 3) % 4]);
      if (h0 < faces.size() && h1 < faces.size()) {
        single[i] = single[h0] = single[h1] = 0;
        break;
      }
    }
  }
  std::vector<const Face*> boundary;
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (single[i]) boundary.push_back(&faces[i]);
  std::sort(boundary.begin(), boundary.end(), [](const Face* a, const Face* b) { return a->order < b->order; });

  TriSurface s;
  s.points = mesh.points;
  for (const Face* f : boundary) {
    if (f->size == 3) {
      s.tris.push_back({f->v[0], f->v[1], f->v[2]});
      continue;
    }
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 4; ++k) c += mesh.points[f->v[static_cast<std::size_t>(k)]];
    const auto ci = static_cast<index_t>(s.points.size());
    s.points.push_back(c / 4.0);
    for (int k = 0; k < 4; ++k) s.tris.push_back({ci, f->v[static_cast<std::size_t>(k)], f->v[static_cast<std::size_t>((k + 1) % 4)]});
  }
  return s;
}

}  // namespace hexflow
