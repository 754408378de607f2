/// Recombination templates, derived by enumeration rather than typed in: every way of cutting a
/// hexahedron, prism or pyramid into tets on its own corners (paper Sec. 3.2, Appendix A;
/// docs/algorithms.md Sec. 8.1-8.2), reduced to classes by the cell's symmetries, and each class
/// compiled into a labelled walk program for the matcher (docs/algorithms.md Sec. 8.4).
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hexflow/engine/cell_tables.h"

namespace hexflow::kernels {

/// Corner labels are the cell's local vertex ids (VTK order, cell_tables.h).
using LabelTet = std::array<std::uint8_t, 4>;

/// One labelled decomposition of a reference cell into tets on its corners. Tets are oriented
/// positively for the ideal cell; a sliver (flat in the ideal cell) gets the orientation its
/// neighbours imply.
struct Decomposition {
  std::vector<LabelTet> tets;
  std::vector<std::uint8_t> diagonal;  ///< per quad face (quad_faces order): 0 = v0-v2, 1 = v1-v3
  int num_slivers = 0;                 ///< tets flat in the ideal cell
};

/// The quad faces of a cell type, outward counter-clockwise (hex 6, prism 3, pyramid 1).
std::span<const std::array<std::uint8_t, 4>> quad_faces(CellType type);

/// Integer ideal coordinates of the reference cell's corners (the VTK unit cell; the pyramid's
/// base is scaled by 2 so that its apex (1,1,1) stays on the lattice).
std::span<const std::array<int, 3>> ideal_corners(CellType type);

/// All corner permutations that map the cell's edge graph onto itself (48 for the hex, 12 for
/// the prism, 8 for the pyramid): the cube's rotations and mirrors, and so on.
std::vector<std::array<std::uint8_t, 8>> cell_symmetries(CellType type);

/// Every labelled decomposition without face slivers, found by advancing-front backtracking
/// over the candidate tets of the ideal cell (docs Sec. 8.2). Deterministic order.
std::vector<Decomposition> enumerate_decompositions(CellType type);

/// A walk step of the labelled matcher: from matched node `from`, cross the facet of its tet
/// opposite label `opposite` and reach node `to`, whose remaining corner is label `apex`.
struct WalkStep {
  std::uint8_t from, to, opposite, apex;
  bool tree;  ///< false: `to` is already matched and the step only checks the adjacency
};

/// The half of a quad face owned by one node: the node's facet opposite label `opposite`.
struct QuadHalf {
  std::uint8_t node, opposite;
};

/// One class of decompositions compiled for matching.
struct Template {
  std::string name;          ///< "H0".."H9", "P0", "Y0"
  CellType type;
  Decomposition rep;         ///< the class representative (lexicographically smallest instance)
  std::vector<std::uint8_t> flat;  ///< per node: 1 for a sliver (flat in the ideal cell)
  std::size_t instances = 0; ///< labelled instances in the class
  std::vector<WalkStep> steps;                   ///< BFS tree arcs first, then closing arcs
  std::vector<std::array<QuadHalf, 2>> quads;    ///< per quad face: the nodes owning its halves
  /// Per node: 1 where a relabelling preserving the tet set can move the root (node 0). The
  /// matcher requires the root to be the smallest tet in these roles (canonical root).
  std::vector<std::uint8_t> root_orbit;
  /// The labellings of the root to try (root label position k -> vertex perm[k] of the mesh tet):
  /// one per orbit of the cell symmetries fixing the decomposition and its root (the 5-tet hex: 1).
  std::vector<LabelTet> root_labellings;
  /// Quad-face corners the root alone spans: (corner, its two neighbours in the face). Their
  /// angles are known once the root is labelled, before any walk.
  std::vector<std::array<std::uint8_t, 3>> root_corners;
  /// Per step: the quad-face corners whose last label that step's apex is (empty where the step
  /// labels nothing new), so the walk tests each angle as soon as it is known. With root_corners,
  /// every corner of every quad face exactly once.
  std::vector<std::vector<std::array<std::uint8_t, 3>>> step_corners;
};

/// The template classes of a cell type, ordered by (tet count, instances descending,
/// representative): 10 for the hex (1 + 5 + 4), 1 for the prism, 1 for the pyramid.
const std::vector<Template>& templates(CellType type);

}  // namespace hexflow::kernels
