/// Point extraction (paper §2.3, algorithms.md §5): in parallel over tets, the lattice points
/// of each tet's parametric image mapped back to space, then merged across tets with the
/// lock-free spatial hash. Deterministic: the same points in the same order at any thread
/// count (candidates are numbered by tet, then lexicographically by lattice point).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"
#include "hexflow/kernels/pointset/edge_transport.h"
#include "hexflow/kernels/pointset/param_singularities.h"

namespace hexflow::kernels {

struct ExtractionParams {
  double face_tolerance = 1e-3;   ///< a lattice point this close (grid cells) outside a face still counts
  double merge_tolerance = 1e-2;  ///< points closer than this fraction of the shortest local edge
                                  ///< length (mean edge of the smallest source tet) merge
  std::size_t max_points_per_tet = 4096;  ///< tets whose image spans more lattice cells are skipped
};

/// The parameterization as extraction reads it.
struct Parameterization {
  const EdgeTransport& transport;          ///< R_ij, g_ij per edge
  const std::vector<IVec3>& translation;   ///< t_ij per edge
  const std::vector<Vec3>& u;              ///< u_i per vertex
  const std::vector<std::uint8_t>& singular_facets;  ///< per tet, bit lf: facet lf singular
};

enum PointFlags : std::uint8_t {
  kPointOnBoundary = 1,  ///< on a boundary facet (snapped onto its plane)
  kPointRegular = 2,     ///< found by at least one non-singular tet
};

struct PointSet {
  std::vector<Vec3> points;
  std::vector<std::uint8_t> flags;  ///< PointFlags
  std::vector<TetId> source_tet;    ///< the tet whose candidate was kept

  std::size_t candidates = 0;          ///< lattice points found before merging
  double merge_tolerance = 0;          ///< the absolute distance below which candidates merged
  std::size_t boundary_points = 0;
  std::size_t singular_only_points = 0;  ///< found only by singular tets
  std::size_t singular_tets = 0;       ///< tets with a singular facet (map of largest volume used)
  std::size_t degenerate_tets = 0;     ///< parametric volume <= 1e-12: skipped
  std::size_t oversized_tets = 0;      ///< more than max_points_per_tet lattice cells: skipped
};

PointSet extract_points(const TetMesh& mesh, const TetAdjacency& adjacency, const MeshEdges& edges,
                        const Parameterization& param, double mean_edge_length, const ExtractionParams& params);

}  // namespace hexflow::kernels
