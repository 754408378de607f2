/// The pipeline's first stage: turn the user's input file into a valid tet mesh T.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"
#include "hexflow/graph/default_size.h"

namespace hexflow::graph {

struct TetInputOptions {
  double surface_target_edge = 0;  ///< for surface inputs: TetGen target edge (0 = surface average)
  /// For surface inputs without a target edge: the default's upper bound (0 = none); the pipeline
  /// passes the hex size asked for, so that tets are never much coarser than the hexes.
  double surface_max_default_edge = 0;
  double surface_quality = 1.414;  ///< TetGen radius-edge bound (0 = none)
  /// For surface inputs: refuse (ResourceError) before TetGen when it would make more tets than
  /// this (0 = no budget); the pipeline's --max-memory.
  double surface_max_tets = 0;
  /// For surface inputs without a target edge or a cap: > 0 applies the default size of a coarse
  /// surface (coarse_surface_default_size, this its tet budget) as the cap and returns it as
  /// TetInput::default_size, the pipeline's hex size where none is given; 0: the average edge.
  double surface_default_size_tets = kCoarseSurfaceDefaultTets;
  /// Renumber the mesh along a Morton curve (engine/spatial_order.h): for callers whose output
  /// names no input vertex or tet (the pipeline), where it makes every later stage's neighbour
  /// reads cache-friendly. Errors still name the file's vertices and tets.
  bool renumber = false;
};

struct TetInput {
  TetMesh mesh;                  ///< positively oriented, no degenerate tets, manifold facets
  std::vector<index_t> file_vertex;  ///< renumbered: mesh vertex -> the file's (else empty)
  bool from_surface = false;     ///< the input was a surface, tetrahedralized here
  std::size_t surface_triangles = 0;
  double target_edge = 0;        ///< TetGen's target edge (surface inputs)
  /// A coarse surface's default hex size (size 0: none applied, see TetInputOptions).
  SurfaceDefaultSize default_size;
  std::size_t steiner_points = 0;
  std::size_t steiner_cap = 0;  ///< TetGen's bound on them (0: none); reached: refinement cut short
  std::string tetgen_switches;  ///< the switches of TetGen's accepted run (surface inputs)
  /// TetGen's quality refinement was asked for but dropped: every refined mesh had a tet with a
  /// zero-area face (kernels/tetgen/tetrahedralize.h).
  bool quality_dropped = false;
  std::string tetgen_retry_reason;  ///< why TetGen was rerun (empty: its first mesh was kept)
  bool split_surface = false;     ///< TetGen ran on the surface split down to its target, kept as it is
  std::size_t flipped_tets = 0;  ///< tets of a negatively oriented mesh that were reoriented
  TetAdjacency adjacency;        ///< of mesh, built by the validation (no stage builds it again)
  double seconds = 0;            ///< wall time of reading + tetrahedralizing
};

/// Reads `path` (tet mesh or closed surface, by extension) and returns a valid tet mesh.
/// Throws InputError naming the file for unreadable files, empty meshes, degenerate tets, mixed
/// orientations or non-manifold facets; GeometryError for surfaces that bound no solid.
TetInput load_tet_input(const std::filesystem::path& path, const TetInputOptions& options);

/// Checks a tet mesh read from `file` (same rules as load_tet_input). The majority orientation
/// is taken as the file's convention: a mostly negative mesh is reoriented (returns the number
/// of tets flipped), and tets against the majority are an error naming the first one. The
/// adjacency it builds of the (reoriented) mesh goes to `adjacency` where that is not null.
std::size_t validate_tet_mesh(TetMesh& mesh, const std::string& file, TetAdjacency* adjacency = nullptr);

}  // namespace hexflow::graph
