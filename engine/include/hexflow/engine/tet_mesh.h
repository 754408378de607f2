/// TetMesh: points and positively oriented tetrahedra as flat arrays (structure of arrays).
#pragma once
#include <vector>

#include "hexflow/engine/geometry.h"
#include "hexflow/engine/index.h"

namespace hexflow {

/// A tetrahedral mesh. Tets hold 4 vertex ids; local facet lf of a tet is the triangle opposite
/// its local vertex lf (see cell_tables.h for the outward vertex order of each facet).
/// Memory: 24 B per vertex + 16 B per tet.
struct TetMesh {
  std::vector<Vec3> points;  ///< #V
  std::vector<Tet> tets;     ///< #T x 4, vertex ids < #V

  index_t num_vertices() const { return static_cast<index_t>(points.size()); }
  index_t num_tets() const { return static_cast<index_t>(tets.size()); }
  double volume(TetId t) const {
    const Tet& c = tets[t];
    return tet_volume(points[c[0]], points[c[1]], points[c[2]], points[c[3]]);
  }
};

/// Orientation census of a tet mesh.
struct TetOrientation {
  std::size_t positive = 0;
  std::size_t inverted = 0;    ///< negative volume
  std::size_t degenerate = 0;  ///< exactly flat (orient3d == 0) or a repeated vertex
  TetId first_inverted = kInvalid;
  TetId first_degenerate = kInvalid;
};

/// Classifies every tet (parallel, deterministic).
TetOrientation classify_tets(const TetMesh& mesh);

/// Swaps two vertices of every negatively oriented tet; returns how many were flipped.
std::size_t orient_tets_positive(TetMesh& mesh);

/// Sum of the signed tet volumes (deterministic).
double total_volume(const TetMesh& mesh);

/// Mean length of the mesh's unique edges (each edge counted once, however many tets share it).
double average_edge_length(const TetMesh& mesh);

/// Number of unique edges.
std::size_t count_unique_edges(const TetMesh& mesh);

/// Vertices referenced by no tet.
std::size_t count_unreferenced_vertices(const TetMesh& mesh);

}  // namespace hexflow
