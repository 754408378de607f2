// The partition pass of the mesh check: the cells against the tet mesh they were recombined from.
//
// A hex's quad faces are bilinear in the file but two triangles in T', so the cells' own volumes
// differ from T's by the warp of their faces (0.02-0.4%). What can be checked exactly is that the
// output is T' regrouped: each tet of T' lies in exactly one cell, and the tets of each cell tile
// it. "Tile" is proved combinatorially: the cell's tets are not inverted, the facets they share
// pair up, and the facets left over are exactly two triangles on each quad face and one on each
// triangle face. Their union is then bounded by the cell's faces (split along those diagonals),
// and non-negative tets with that boundary cover its inside exactly once.
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "check/check_detail.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels::detail {

namespace {

using Range = oneapi::tbb::blocked_range<std::size_t>;

bool less_xyz(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

// Output vertex -> reference vertex with bitwise the same coordinates (kInvalid if none; the
// smallest id among duplicates).
std::vector<index_t> match_vertices(const std::vector<Vec3>& out, const std::vector<Vec3>& ref) {
  std::vector<index_t> by_xyz(ref.size());
  oneapi::tbb::parallel_for(Range(0, ref.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) by_xyz[i] = static_cast<index_t>(i);
  });
  oneapi::tbb::parallel_sort(by_xyz.begin(), by_xyz.end(), [&](index_t a, index_t b) {
    return less_xyz(ref[a], ref[b]) || (!less_xyz(ref[b], ref[a]) && a < b);
  });
  std::vector<index_t> map(out.size(), kInvalid);
  oneapi::tbb::parallel_for(Range(0, out.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const auto it = std::lower_bound(by_xyz.begin(), by_xyz.end(), out[v],
                                       [&](index_t a, const Vec3& x) { return less_xyz(ref[a], x); });
      if (it != by_xyz.end() && ref[*it] == out[v]) map[v] = *it;
    }
  });
  return map;
}

// (vertex, cell) incidences sorted by vertex then cell, as CSR over the reference vertices.
struct VertexCells {
  std::vector<std::size_t> ptr;
  std::vector<std::uint32_t> cell;
};

VertexCells vertex_cells(const CellIndex& cells, const std::vector<std::uint8_t>& usable,
                         const std::vector<index_t>& map, std::size_t num_ref_vertices) {
  std::vector<std::uint64_t> pairs;
  pairs.reserve(8 * cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (!usable[c]) continue;
    for (index_t v : cells.verts(c)) pairs.push_back(std::uint64_t{map[v]} << 32 | c);
  }
  oneapi::tbb::parallel_sort(pairs.begin(), pairs.end());
  VertexCells vc;
  vc.cell.resize(pairs.size());
  vc.ptr.assign(num_ref_vertices + 1, 0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    vc.cell[k] = static_cast<std::uint32_t>(pairs[k] & 0xffffffffu);
    ++vc.ptr[(pairs[k] >> 32) + 1];
  }
  for (std::size_t v = 0; v < num_ref_vertices; ++v) vc.ptr[v + 1] += vc.ptr[v];
  return vc;
}

// The cell's vertices in reference ids.
struct MappedCell {
  std::array<index_t, 8> v{};
  std::size_t n = 0;
  bool has(index_t x) const { return std::find(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n), x) != v.begin() + static_cast<std::ptrdiff_t>(n); }
};

MappedCell mapped(const CellIndex& cells, std::size_t c, const std::vector<index_t>& map) {
  MappedCell m;
  const auto v = cells.verts(c);
  m.n = v.size();
  for (std::size_t k = 0; k < m.n; ++k) m.v[k] = map[v[k]];
  return m;
}

// Is {a,b,c,d} the vertex set of a quad face of the cell?
bool is_quad_face(const CellIndex& cells, std::size_t c, const MappedCell& m, const Tet& t) {
  std::size_t index = 0;
  for (const CellFace& f : cell_info(cells.type_of(c, index)).faces) {
    if (f.size != 4) continue;
    bool all = true;
    for (index_t x : t) {
      bool in = false;
      for (int k = 0; k < 4; ++k) in = in || m.v[f.v[k]] == x;
      all = all && in;
    }
    if (all) return true;
  }
  return false;
}

bool is_tet_cell(const CellIndex& cells, std::size_t c) {
  std::size_t index = 0;
  return cells.type_of(c, index) == CellType::Tet;
}

// Do the tets `own` tile cell c? (see the file comment)
bool tiles(const CellIndex& cells, std::size_t c, const MappedCell& m, const TetMesh& ref, std::span<const TetId> own) {
  std::size_t index = 0;
  const CellType type = cells.type_of(c, index);
  if (own.empty()) return false;
  if (type == CellType::Tet) return own.size() == 1;  // its four vertices are the cell's
  // Per-thread scratch: this runs once per cell.
  thread_local std::vector<std::array<index_t, 3>> facets, free;
  facets.clear();
  free.clear();
  for (TetId t : own) {
    const Tet& tv = ref.tets[t];
    if (orient3d(ref.points[tv[0]], ref.points[tv[1]], ref.points[tv[2]], ref.points[tv[3]]) < 0) return false;
    for (const auto& f : kTetFacetVerts) {
      std::array<index_t, 3> k = {tv[f[0]], tv[f[1]], tv[f[2]]};
      std::sort(k.begin(), k.end());
      facets.push_back(k);
    }
  }
  std::sort(facets.begin(), facets.end());
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i;
    while (j < facets.size() && facets[j] == facets[i]) ++j;
    if (j - i == 1) free.push_back(facets[i]);
    else if (j - i > 2) return false;  // three tets on one triangle: they overlap
    i = j;
  }
  const auto& faces = cell_info(type).faces;
  std::size_t expected = 0;
  for (const CellFace& f : faces) expected += f.size == 4 ? 2 : 1;
  if (free.size() != expected) return false;
  for (const CellFace& f : faces) {
    // The free triangles on this face, by the face corner each one misses (a quad's two halves
    // miss opposite corners: they share a diagonal).
    std::array<int, 2> missing{-1, -1};
    std::size_t on = 0;
    for (const auto& tri : free) {
      int hits = 0, miss = 0;
      for (int k = 0; k < f.size; ++k) {
        const bool in = std::find(tri.begin(), tri.end(), m.v[f.v[k]]) != tri.end();
        hits += in ? 1 : 0;
        if (!in) miss = k;
      }
      if (hits != 3) continue;
      if (on < 2) missing[on] = miss;
      ++on;
    }
    if (on != (f.size == 4 ? 2u : 1u)) return false;
    if (f.size == 4 && (missing[0] == missing[1] || (missing[0] - missing[1]) % 2 != 0)) return false;
  }
  return true;
}

}  // namespace

void check_partition(const CellIndex& cells, const std::vector<std::uint8_t>& bad_cell, const TetMesh& ref,
                     double tolerance, Tallies& tallies, MeshCheckResult& result) {
  const std::size_t nt = ref.tets.size(), nc = cells.size();
  const std::vector<index_t> map = match_vertices(cells.mesh.points, ref.points);
  // A cell with a vertex that is no reference vertex cannot be made of reference tets.
  std::vector<std::uint8_t> usable(nc, 0);
  oneapi::tbb::parallel_for(Range(0, nc, kGrainCheap), [&](const Range& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      if (bad_cell[c]) continue;
      bool ok = true;
      for (index_t v : cells.verts(c)) ok = ok && map[v] != kInvalid;
      usable[c] = ok ? 1 : 0;
    }
  });
  const VertexCells vc = vertex_cells(cells, usable, map, ref.points.size());

  // Owner of each tet: among the cells holding its four vertices the one with the fewest corners
  // (a tet left as a cell is its own owner even on a neighbour's quad), then the first.
  std::vector<std::uint32_t> owner(nt, std::uint32_t(-1));
  std::vector<std::uint8_t> sliver(nt, 0);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const Tet& tv = ref.tets[t];
      std::size_t holders = 0, best_n = 9;
      std::uint32_t best = std::uint32_t(-1), other = best;
      for (std::size_t k = vc.ptr[tv[0]]; k != vc.ptr[tv[0] + 1]; ++k) {
        const std::uint32_t c = vc.cell[k];
        const MappedCell m = mapped(cells, c, map);
        if (!(m.has(tv[1]) && m.has(tv[2]) && m.has(tv[3]))) continue;
        ++holders;
        if (m.n < best_n) other = best, best = c, best_n = m.n;
        else other = c;
      }
      if (holders == 1) {
        owner[t] = best;
      } else if (holders == 2 && is_quad_face(cells, other, mapped(cells, other, map), tv) &&
                 (is_tet_cell(cells, best) || is_quad_face(cells, best, mapped(cells, best, map), tv))) {
        // The flat tet on a quad: a cell of its own, or between two triangulations of a quad
        // that two cells share (then the first of them has it).
        owner[t] = best;
        sliver[t] = is_tet_cell(cells, best) ? 0 : 1;
      } else {
        tally(tallies, Violation::UncoveredTet).hit(t);
      }
    }
  });

  // The tets of each cell, in cell order then tet order.
  std::vector<std::uint64_t> pairs;
  pairs.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t)
    if (owner[t] != std::uint32_t(-1)) pairs.push_back(std::uint64_t{owner[t]} << 32 | t);
  oneapi::tbb::parallel_sort(pairs.begin(), pairs.end());
  std::vector<std::size_t> ptr(nc + 1, 0);
  std::vector<TetId> own(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    own[k] = static_cast<TetId>(pairs[k] & 0xffffffffu);
    ++ptr[(pairs[k] >> 32) + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) ptr[c + 1] += ptr[c];
  std::vector<double> cell_volume(nc, 0.0);
  oneapi::tbb::parallel_for(Range(0, nc, 256), [&](const Range& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      if (bad_cell[c]) continue;
      const std::span<const TetId> mine(own.data() + ptr[c], ptr[c + 1] - ptr[c]);
      for (TetId t : mine) cell_volume[c] += ref.volume(t);
      if (!usable[c] || !tiles(cells, c, mapped(cells, c, map), ref, mine)) tally(tallies, Violation::UntiledCell).hit(c);
    }
  });

  PartitionSummary s;
  s.tets = nt;
  s.shared_slivers = deterministic_sum(nt, std::size_t{0}, [&](std::size_t t) { return std::size_t{sliver[t]}; });
  s.tet_volume = deterministic_sum(nt, 0.0, [&](std::size_t t) { return ref.volume(static_cast<TetId>(t)); });
  s.partition_volume = deterministic_sum(nc, 0.0, [&](std::size_t c) { return cell_volume[c]; });
  const double rel = std::abs(s.partition_volume - s.tet_volume) / std::max(std::abs(s.tet_volume), 1e-300);
  if (!(rel <= tolerance)) tally(tallies, Violation::PartitionVolume).hit(0);
  result.partition = s;

  auto describe = [&](Violation v, std::string text) {
    if (tally(tallies, v).any()) result.violations[static_cast<std::size_t>(v)].first = std::move(text);
  };
  const auto& ut = tally(tallies, Violation::UncoveredTet);
  if (ut.any()) {
    const std::size_t t = ut.first.load();
    const Tet& tv = ref.tets[t];
    describe(Violation::UncoveredTet, "reference tet " + std::to_string(t) + " (vertices " + std::to_string(tv[0]) + " " +
                                          std::to_string(tv[1]) + " " + std::to_string(tv[2]) + " " +
                                          std::to_string(tv[3]) + ") lies in no cell or in two");
  }
  const auto& uc = tally(tallies, Violation::UntiledCell);
  if (uc.any()) {
    const std::size_t c = uc.first.load();
    describe(Violation::UntiledCell, cells.name(c) + ": " +
                                         (usable[c] ? std::to_string(ptr[c + 1] - ptr[c]) + " reference tets do not tile it"
                                                    : std::string("a vertex that is no vertex of the reference")));
  }
  describe(Violation::PartitionVolume, "volume as tets " + std::to_string(s.partition_volume) + " against " +
                                           std::to_string(s.tet_volume) + " (relative difference " + std::to_string(rel) +
                                           ", tolerance " + std::to_string(tolerance) + ")");
}

}  // namespace hexflow::kernels::detail
