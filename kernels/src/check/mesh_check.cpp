// The mesh check: per-cell validity and volumes here, faces in face_matching.cpp.
#include "hexflow/kernels/check/mesh_check.h"

#include <oneapi/tbb/parallel_for.h>

#include <cmath>
#include <cstdio>

#include "check/cell_corners.h"
#include "check/check_detail.h"
#include "hexflow/engine/hexdom_boundary.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/self_intersection.h"

namespace hexflow::kernels {

namespace detail {

CellIndex::CellIndex(const HexDomMesh& m) : mesh(m) {
  for (std::size_t t = 0; t < 4; ++t) begin[t + 1] = begin[t] + m.num_cells(kAllCellTypes[t]);
}

CellType CellIndex::type_of(std::size_t cell, std::size_t& index) const {
  std::size_t t = 0;
  while (cell >= begin[t + 1]) ++t;
  index = cell - begin[t];
  return kAllCellTypes[t];
}

std::span<const index_t> CellIndex::verts(std::size_t cell) const {
  std::size_t index = 0;
  const CellType type = type_of(cell, index);
  return mesh.cell(type, index);
}

std::string CellIndex::name(std::size_t cell) const {
  std::size_t index = 0;
  const CellType type = type_of(cell, index);
  return std::string(cell_info(type).name) + " " + std::to_string(index);
}

}  // namespace detail

const char* violation_name(Violation v) {
  static constexpr std::array<const char*, kNumViolations> names = {
      "malformed cell",   "non-positive cell", "inverted corner", "face on more than two cells",
      "mismatched face",  "quad half reused",  "edge on a quad diagonal", "quads in partial contact",
      "open boundary",    "volume mismatch", "reference tet not in exactly one cell",
      "cell not tiled by reference tets", "partition volume mismatch", "boundary farther than epsilon",
      "volume unlike the input's", "self-intersecting boundary"};
  return names[static_cast<std::size_t>(v)];
}

bool MeshCheckResult::ok() const { return violation_count() == 0; }

std::size_t MeshCheckResult::violation_count() const {
  std::size_t n = 0;
  for (const auto& v : violations) n += v.count;
  return n;
}

std::string MeshCheckResult::summary() const {
  if (ok()) return "ok";
  std::string s = std::to_string(violation_count()) + " violation" + (violation_count() == 1 ? "" : "s") + ":";
  const char* sep = " ";
  for (std::size_t k = 0; k < kNumViolations; ++k) {
    if (!violations[k].count) continue;
    s += sep + std::string(violation_name(static_cast<Violation>(k))) + " x" + std::to_string(violations[k].count) +
         " (first: " + violations[k].first + ")";
    sep = "; ";
  }
  return s;
}

namespace {

using detail::CellIndex;
using detail::Tallies;

// Malformed cells (ids out of range, repeated vertices) are marked and skip every other test.
std::vector<std::uint8_t> find_malformed(const CellIndex& cells, Tallies& tallies) {
  std::vector<std::uint8_t> bad(cells.size(), 0);
  const std::size_t nv = cells.mesh.points.size();
  oneapi::tbb::parallel_for(std::size_t{0}, cells.size(), [&](std::size_t c) {
    const auto v = cells.verts(c);
    for (std::size_t a = 0; a < v.size() && !bad[c]; ++a) {
      if (v[a] >= nv) bad[c] = 1;
      for (std::size_t b = 0; b < a; ++b)
        if (v[a] == v[b]) bad[c] = 1;
    }
    if (bad[c]) detail::tally(tallies, Violation::BadCell).hit(c);
  });
  return bad;
}

// Cell volumes (deterministic sum) and the exact sign of every corner tet.
void check_volumes(const CellIndex& cells, const std::vector<std::uint8_t>& bad, Tallies& tallies,
                   MeshCheckResult& result) {
  const auto& p = cells.mesh.points;
  result.volume = deterministic_sum(cells.size(), 0.0, [&](std::size_t c) {
    if (bad[c]) return 0.0;
    std::size_t index = 0;
    const CellType type = cells.type_of(c, index);
    const auto v = cells.verts(c);
    const double vol = cell_volume(type, p, v);
    if (!(vol > 0)) detail::tally(tallies, Violation::NonPositiveCell).hit(c);
    const auto corners = detail::corner_tets(type);
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const auto& t = corners[k];
      if (orient3d(p[v[t[0]]], p[v[t[1]]], p[v[t[2]]], p[v[t[3]]]) <= 0) {
        detail::tally(tallies, Violation::InvertedCorner).hit(std::uint64_t{c} * 8 + k);
        break;
      }
    }
    return vol;
  });
}

}  // namespace

MeshCheckResult check_hexdom(const HexDomMesh& mesh, const MeshCheckParams& params) {
  MeshCheckResult result;
  for (CellType t : kAllCellTypes) result.cells[static_cast<std::size_t>(t)] = mesh.num_cells(t);
  result.vertices = mesh.points.size();
  const CellIndex cells(mesh);
  Tallies tallies;
  const auto bad = find_malformed(cells, tallies);
  result.unreferenced_vertices = count_unreferenced_vertices(mesh);
  check_volumes(cells, bad, tallies, result);
  detail::check_faces(cells, bad, tallies, result);
  if (params.reference_tets) detail::check_partition(cells, bad, *params.reference_tets, params.partition_tolerance, tallies, result);
  if (params.reference_volume) {
    const double ref = *params.reference_volume;
    const double rel = std::abs(result.volume - ref) / std::max(std::abs(ref), 1e-300);
    if (!(rel <= params.volume_tolerance)) {
      detail::tally(tallies, Violation::VolumeMismatch).hit(0);
      result.violations[static_cast<std::size_t>(Violation::VolumeMismatch)].first =
          "volume " + std::to_string(result.volume) + " against " + std::to_string(ref) + " (relative difference " +
          std::to_string(rel) + ", tolerance " + std::to_string(params.volume_tolerance) + ")";
    }
  }
  // Only a closed boundary of well-formed cells is a surface to test.
  if (params.self_intersection && !detail::tally(tallies, Violation::OpenBoundary).any() &&
      !detail::tally(tallies, Violation::BadCell).any()) {
    const TriSurface boundary = hexdom_boundary_surface(mesh);
    if (const SelfIntersections si = find_self_intersections(boundary); si.count) {
      detail::tally(tallies, Violation::SelfIntersectingBoundary).count += si.count;
      const Tri& t = boundary.tris[si.examples[0].first];
      result.violations[static_cast<std::size_t>(Violation::SelfIntersectingBoundary)].first =
          std::to_string(si.count) + " pairs of boundary faces cross or touch (first near vertex " +
          std::to_string(t[0] < mesh.points.size() ? t[0] : t[1]) + "): parts overlap or touch without sharing vertices";
    }
  }
  if (params.input_volume) {
    const double ref = *params.input_volume;
    const double rel = std::abs(result.volume - ref) / std::max(std::abs(ref), 1e-300);
    if (!(rel <= params.input_volume_tolerance)) {
      auto g = [](double x) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", x);
        return std::string(buf);
      };
      detail::tally(tallies, Violation::InputVolume).hit(0);
      result.violations[static_cast<std::size_t>(Violation::InputVolume)].first =
          "volume " + g(result.volume) + " against the input's " + g(ref) + " (relative difference " + g(rel) +
          ", tolerance " + g(params.input_volume_tolerance) +
          "; a part thinner than epsilon loses volume within the distance bound: a smaller --epsilon or --size)";
    }
  }
  if (params.boundary) {
    const auto& b = *params.boundary;
    if (!(b.to_input <= b.epsilon && b.from_input <= b.epsilon)) {
      detail::tally(tallies, Violation::BoundaryDistance).hit(0);
      result.violations[static_cast<std::size_t>(Violation::BoundaryDistance)].first =
          "the boundary is " + std::to_string(b.to_input) + " from the input's, the input's " +
          std::to_string(b.from_input) + " from it (Hausdorff), above " +
          (b.gross ? "twice the cell size, " + std::to_string(b.epsilon) + ": not a mesh of that input"
                   : "epsilon " + std::to_string(b.epsilon) + " (a larger --epsilon or a smaller --size meets it)");
    }
  }
  // Cell-level firsts are described from their keys; the face pass described its own.
  auto cell_first = [&](Violation v, const std::string& what) {
    const auto& t = tallies[static_cast<std::size_t>(v)];
    if (!t.any()) return;
    const std::uint64_t key = t.first.load();
    const std::size_t c = v == Violation::InvertedCorner ? key / 8 : key;
    std::string text = cells.name(c) + ": " + what;
    if (v == Violation::InvertedCorner) {
      std::size_t index = 0;
      const auto corner = detail::corner_tets(cells.type_of(c, index))[key % 8][0];
      text += " at its local corner " + std::to_string(corner) + " (vertex " + std::to_string(cells.verts(c)[corner]) + ")";
    }
    result.violations[static_cast<std::size_t>(v)].first = text;
  };
  cell_first(Violation::BadCell, "a vertex id out of range or repeated");
  cell_first(Violation::NonPositiveCell, "volume <= 0");
  cell_first(Violation::InvertedCorner, "inverted");
  for (std::size_t k = 0; k < kNumViolations; ++k) result.violations[k].count = tallies[k].count.load();
  return result;
}

}  // namespace hexflow::kernels
