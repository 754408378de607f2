/// Internals shared by the mesh check's passes: cell numbering, violation tallies, face records.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hexflow/kernels/check/mesh_check.h"

namespace hexflow::kernels::detail {

/// Cells numbered globally in kAllCellTypes order (hexes, prisms, pyramids, tets), each type in
/// file order, so that "first" violations are the same at any thread count.
struct CellIndex {
  const HexDomMesh& mesh;
  std::array<std::size_t, 5> begin{};  ///< per position in kAllCellTypes, then the total

  explicit CellIndex(const HexDomMesh& m);
  std::size_t size() const { return begin[4]; }
  CellType type_of(std::size_t cell, std::size_t& index) const;
  std::span<const index_t> verts(std::size_t cell) const;
  std::string name(std::size_t cell) const;  ///< "hexahedron 17"
};

/// Count and smallest key of one violation kind, updated lock-free from any thread.
struct Tally {
  std::atomic<std::size_t> count{0};
  std::atomic<std::uint64_t> first{std::numeric_limits<std::uint64_t>::max()};
  void hit(std::uint64_t key) {
    count.fetch_add(1, std::memory_order_relaxed);
    std::uint64_t cur = first.load(std::memory_order_relaxed);
    while (key < cur && !first.compare_exchange_weak(cur, key, std::memory_order_relaxed)) {
    }
  }
  bool any() const { return count.load() != 0; }
};
using Tallies = std::array<Tally, kNumViolations>;
inline Tally& tally(Tallies& t, Violation v) { return t[static_cast<std::size_t>(v)]; }

/// One face of one cell: its sorted vertex set (triangles padded with kInvalid) and its owner.
struct FaceRecord {
  std::array<index_t, 4> key;
  std::uint32_t cell;  ///< global cell id (CellIndex)
  std::uint8_t local;  ///< face number in cell_info(type).faces
  std::uint8_t size;   ///< 3 or 4
};

/// The face pass: matching, the quad/two-triangle pairs, the boundary's closure, the diagonal
/// rules. Fills the counters of `result` and the tallies; describes first violations itself.
void check_faces(const CellIndex& cells, const std::vector<std::uint8_t>& bad_cell, Tallies& tallies,
                 MeshCheckResult& result);

/// The partition pass against the reference tets: UncoveredTet, UntiledCell, PartitionVolume;
/// fills result.partition and describes its first violations itself.
void check_partition(const CellIndex& cells, const std::vector<std::uint8_t>& bad_cell, const TetMesh& ref,
                     double tolerance, Tallies& tallies, MeshCheckResult& result);

}  // namespace hexflow::kernels::detail
