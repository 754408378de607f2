/// Tet-to-hex recombination (paper Sec. 3.2): labelled template matching in parallel, quality and
/// compatibility of the candidates, and the greedy selection of Algorithm 2, exact in parallel.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/no_init_allocator.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::kernels {

struct RecombineParams {
  bool hexes = true;
  bool prisms = true;
  bool pyramids = true;
  /// Early rejection: a candidate whose quad corner angles deviate from 90 degrees by more than
  /// this, or whose quads fold along their diagonal by more than this, is dropped (docs Sec. 9.1).
  /// 40 and not 45-60: on lattice points, sheared hexes have corners of exactly 45 or 135 degrees,
  /// and letting them in multiplies the candidates (x7 on a Kuhn grid) for no selected hex.
  double max_angle_deviation_deg = 40.0;
  /// Hexes whose scaled Jacobian (9-point Verdict variant) is not above this are dropped. 0.2 is
  /// an FEM validity floor; it also drops the genuine but folded 5-tet "hex" that the central-tet
  /// template finds around the interior sliver of a 7-tet decomposition (docs Sec. 8.3).
  double min_scaled_jacobian = 0.2;
  bool merge_slivers = true;  ///< absorb flat tets glued on quad faces (MergeSlivers)
};

/// A recognized primitive. Memory: 104 B. (The double goes last: after the slivers it cost 11 B of
/// padding, 112 B, and every pass over millions of candidates reads the padding too.)
struct Candidate {
  std::array<index_t, 8> corners{};  ///< VTK order, positively oriented; kInvalid past the cell's size
  std::array<index_t, 7> tets{};     ///< the matched tets, sorted, kInvalid-padded (the canonical form)
  std::array<index_t, 6> slivers{};  ///< per quad face, a flat tet glued on both halves, or kInvalid
  CellType type = CellType::Hex;
  std::uint8_t num_tets = 0;
  std::uint8_t template_id = 0;      ///< index into templates(type)
  /// Per quad face: bit 0 when diagonal v0-v2 is a mesh edge of this candidate, bit 1 for v1-v3
  /// (both when a face sliver carries the two).
  std::array<std::uint8_t, 6> diagonals{};
  double error = 0;                  ///< E(H) = the paper's Q(H): 0 for a perfect cell, smaller is better
};
static_assert(sizeof(Candidate) == 104);

/// Number of vertices and quad faces of a candidate's cell type.
/// (Inline: the selection asks for it in every inner loop.)
inline int num_corners(CellType type) {
  constexpr int kCorners[4] = {4, 8, 6, 5};  // CellType order: tet, hex, prism, pyramid
  return kCorners[static_cast<std::size_t>(type)];
}
inline int num_quads(CellType type) {
  constexpr int kQuads[4] = {0, 6, 3, 1};
  return kQuads[static_cast<std::size_t>(type)];
}

/// The total order of Algorithm 2: hexes before prisms before pyramids, then smaller error
/// first (best shaped first: the paper's "decreasing Q" read as a quality, here an error), then
/// the sorted tet tuple, which makes it strict.
bool precedes(const Candidate& a, const Candidate& b);

/// The candidates of a mesh: sizing this vector leaves new elements unset (they are filled in
/// parallel); a Candidate made on its own with `Candidate c;` still gets its default members.
using CandidateList = std::vector<Candidate, NoInitAllocator<Candidate>>;

/// Every primitive of `mesh`, each once, validated and sorted by precedes(). Deterministic at
/// any thread count. Precondition: positively oriented tets; `adj` built from `mesh`.
CandidateList match_candidates(const TetMesh& mesh, const TetAdjacency& adj, const RecombineParams& params);

/// C(H1, H2) of paper Sec. 3.2.4, all four rules (docs Sec. 9.2). Face slivers are optional
/// members: two candidates sharing only a face sliver stay compatible. A shared tet is only
/// looked for where four corners are shared (a tet listed by a matched candidate has its four
/// vertices among the corners: the selections' precondition). A kInvalid tet id is no tet: two
/// candidates given without tet ids are compared by rules 2-4 only.
bool incompatible(const Candidate& a, const Candidate& b);

/// Algorithm 2, one candidate after the other (the reference). `sorted` must be ordered by
/// precedes(), and a tet id (core or face sliver) listed by two candidates must have its four
/// vertices among the corners of both (true of matched ones, whose tets span their corners):
/// then such a pair shares four corners and incompatible() sees the shared tet. Returns one flag
/// per candidate.
std::vector<std::uint8_t> select_sequential(index_t num_vertices, std::span<const Candidate> sorted);

/// How select_parallel cut the work: lanes (1: the candidates one after the other), the vertices
/// where lanes meet, the candidates with a corner there, and the entries of those vertices' lists.
struct SelectionStats {
  std::size_t lanes = 1, shared_vertices = 0, boundary_candidates = 0, shared_list_entries = 0;
};

/// The same selection computed in parallel (docs Sec. 9.4): the vertices are cut into one interval
/// per thread (at most 64, with 512 candidates each at least) along a space-filling curve
/// (`vertex_rank`: each vertex's place on it, a value in [0, num_vertices), ties allowed; empty
/// when the vertex numbers are that place, as in a mesh numbered along the Morton curve), each
/// lane decides its own candidates in order, and where lanes meet a candidate waits only for the
/// earlier candidates of other lanes that are incompatible with it. A candidate is rejected as
/// soon as an accepted cell owning one of its tets or slivers conflicts with it (that cell
/// precedes it). So the result equals select_sequential at any thread count, with any rank (a
/// rank that is not spatial costs time, never correctness; one out of range is an InternalError).
/// The same precondition, and corners below num_vertices and distinct within a candidate (true
/// of matched ones; checked in debug builds): a shared core tet then conflicts without a look at
/// the owner (rule 1, with the four shared corners the precondition gives).
std::vector<std::uint8_t> select_parallel(index_t num_vertices, std::span<const Candidate> sorted,
                                          std::span<const index_t> vertex_rank = {}, SelectionStats* stats = nullptr);

struct RecombineStats {
  std::array<std::size_t, 4> cells{};       ///< indexed by CellType
  std::array<std::size_t, 4> candidates{};  ///< matched candidates by CellType
  double hnbr = 0;                          ///< hexes / all cells
  double hvol = 0;                          ///< hex volume / total volume (hex volume = its tets')
  /// Scaled Jacobian of the hexes, Verdict's 9-point variant (8 corners + centre), in [-1, 1].
  double sj_mean = 0, sj_stddev = 0, sj_min = 0;
  std::vector<std::size_t> hex_template_use;  ///< selected hexes per templates(Hex) class
  std::array<std::size_t, 7> hex_slivers{};   ///< selected hexes by number of merged face slivers
  std::size_t merged_slivers = 0;
};

struct RecombineResult {
  HexDomMesh mesh;  ///< the input points, the selected cells, then the remaining tets
  RecombineStats stats;
};

/// Builds the hex-dominant mesh from the selected candidates; gives each face sliver to the first
/// (by precedes) selected candidate that lists it.
RecombineResult assemble_hexdom(const TetMesh& mesh, std::span<const Candidate> sorted,
                                std::span<const std::uint8_t> selected);

/// Scaled Jacobian of a hex (Verdict hex_scaled_jacobian: min over the 8 corners and the centre).
double hex_scaled_jacobian(std::span<const Vec3> points, const std::array<index_t, 8>& hex);

/// match_candidates + select_parallel + assemble_hexdom.
RecombineResult recombine(const TetMesh& mesh, const RecombineParams& params);

}  // namespace hexflow::kernels
