/// Spatial (Morton, Z-order) keys and orders: the kernels whose cost is neighbour reads keep
/// those reads in cache by numbering their unknowns along a space-filling curve.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/geometry.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow {

/// Quantizes positions to 21 bits per axis of a box and interleaves the bits (x lowest).
class MortonCoder {
 public:
  explicit MortonCoder(const BoundingBox& box);
  std::uint64_t operator()(const Vec3& x) const;

 private:
  Vec3 lo_, scale_;
};

/// 0..n-1 sorted by (key[i], i): the order depends on the keys alone, at any thread count.
std::vector<index_t> order_by_key(std::span<const std::uint64_t> key);

/// The inverse of order_by_key: each element's position in that order.
std::vector<index_t> rank_by_key(std::span<const std::uint64_t> key);

/// The inverse of a permutation (order[i] = old index of new element i -> new index of each).
std::vector<index_t> inverse_permutation(std::span<const index_t> order);

/// A tet mesh renumbered along the Morton curve of its bounding box: vertices by position, tets
/// by centroid, ties by the old number, each tet keeping its corner order (and orientation).
/// Meshes from files and from TetGen are seldom numbered so, and every kernel that reads a
/// tet's or a vertex's neighbours then misses the cache (the 1 M engine block as TetGen numbers
/// it: 10% slower end to end). Deterministic: it depends on the coordinates and the old numbering.
struct MortonRenumbering {
  TetMesh mesh;
  std::vector<index_t> old_vertex, old_tet;  ///< new -> old
  std::vector<index_t> new_vertex, new_tet;  ///< old -> new
};
MortonRenumbering renumber_along_morton(const TetMesh& mesh);

/// Whether renumber_along_morton would keep every number (a mesh it made, for one): a kernel that
/// wants a Morton-numbered mesh can then read this one instead of a copy.
bool is_morton_ordered(const TetMesh& mesh);

/// Each vertex's place along the Morton curve of the mesh's box (ties by number); empty when that
/// is its number already (a mesh numbered along the curve), so that a caller can pass it on as is.
std::vector<index_t> morton_vertex_rank(const TetMesh& mesh);

}  // namespace hexflow
