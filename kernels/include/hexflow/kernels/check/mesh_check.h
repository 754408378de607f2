/// Validation of a hex-dominant mesh (`hexflow check`, and `hexflow mesh` on its own output):
/// every cell positive, the cells conforming (a quad face against two triangles being the one
/// tolerated non-conformity), none of the configurations forbidden by the compatibility rules
/// (algorithms.md 9.2), a closed boundary, the total volume against a reference, and, given the
/// tet mesh the cells came from, that they partition it exactly.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "hexflow/engine/hexdom_mesh.h"

namespace hexflow::kernels {

enum class Violation : std::uint8_t {
  BadCell,           ///< a vertex id out of range or repeated within a cell
  NonPositiveCell,   ///< the cell's volume (faces fanned around their centroids) is <= 0
  InvertedCorner,    ///< a corner tet (corner + its edge neighbours) is not positive (exact)
  OverusedFace,      ///< a face shared by more than two cells: non-manifold
  FaceMismatch,      ///< a face shared by two cells from the same side, or a crossed quad
  UnmatchedQuadHalf, ///< a triangle claimed as half of two different quads
  EdgeOnDiagonal,    ///< an edge of a non-tet cell is a diagonal of another cell's quad (rule 2;
                     ///< a quad against two triangles has only their shared edge as diagonal)
  CrossedQuads,      ///< quads of two cells share 3 vertices, or 2 opposite in one (rules 3, 4)
  OpenBoundary,      ///< a boundary edge not used exactly once in each direction
  VolumeMismatch,    ///< total volume differs from the reference by more than the tolerance
  // Against the tet mesh the cells were recombined from (MeshCheckParams::reference_tets):
  UncoveredTet,      ///< a reference tet in no cell, or in two cells without being the flat
                     ///< tet between their shared quad's two triangulations
  UntiledCell,       ///< a cell not tiled by its reference tets (or with a vertex not among theirs)
  PartitionVolume,   ///< the cells' volume as their tets differs from the reference's
  BoundaryDistance,  ///< the boundary is farther than epsilon from the input's (MeshCheckParams::boundary)
  InputVolume,       ///< total volume differs from the input solid's (MeshCheckParams::input_volume)
  SelfIntersectingBoundary,  ///< boundary faces cross or touch (MeshCheckParams::self_intersection)
};
inline constexpr std::size_t kNumViolations = 16;
const char* violation_name(Violation v);

struct MeshCheckParams {
  std::optional<double> reference_volume;  ///< compare the total volume with it when set
  double volume_tolerance = 0.05;          ///< relative
  /// The tet mesh the cells were recombined from (T'), vertices matched by exact coordinates.
  /// When set, the check also proves that the cells partition it: every tet lies in exactly one
  /// cell (its four vertices among the cell's corners), and the tets of each cell tile it (the
  /// facets they do not share pair up into the cell's faces). Then the cells, each taken as the
  /// union of its tets, have exactly T's volume; `partition_tolerance` bounds the rounding.
  const TetMesh* reference_tets = nullptr;
  double partition_tolerance = 1e-9;  ///< relative
  /// The two-sided Hausdorff distance between the mesh's boundary and the input's, as measured by
  /// the refinement (which built the boundary), and the bound it must meet.
  struct BoundaryDistance {
    double to_input = 0, from_input = 0, epsilon = 0;
    /// `epsilon` is not the distance bound but twice the cell size: where the bound itself is
    /// not enforced, a boundary that far away is still no mesh of that input.
    bool gross = false;
  };
  std::optional<BoundaryDistance> boundary;
  /// The volume of the solid the mesh stands for, and the relative difference allowed. The
  /// boundary distance bounds the volume difference by about epsilon x area only: a part
  /// thinner than epsilon can lose most of its volume within it.
  std::optional<double> input_volume;
  double input_volume_tolerance = 0.05;
  /// Also test the boundary (quads fanned from their centroids) for self-intersection: parts of
  /// a mesh that overlap, or touch without sharing vertices, are otherwise conforming and closed.
  bool self_intersection = false;
};

/// The cells as a partition of the reference tets (when MeshCheckParams::reference_tets is set).
struct PartitionSummary {
  std::size_t tets = 0;              ///< reference tets
  std::size_t shared_slivers = 0;    ///< flat tets on a quad shared by two cells (given to one)
  double tet_volume = 0;             ///< of the reference tets
  double partition_volume = 0;       ///< sum over the cells of their tets' volumes
};

/// A violation kind: how many, and the first one in a fixed order (thread-count independent).
struct ViolationSummary {
  std::size_t count = 0;
  std::string first;  ///< "hexahedron 17: ..." (cells numbered per type, from 0, file order)
};

struct MeshCheckResult {
  std::array<std::size_t, 4> cells{};  ///< indexed by CellType
  std::size_t vertices = 0, unreferenced_vertices = 0;
  double volume = 0;                   ///< sum of the cell volumes
  std::size_t interior_faces = 0;      ///< matched pairs (conforming)
  std::size_t quad_triangle_pairs = 0; ///< tolerated: a quad against two triangles
  std::size_t boundary_triangles = 0, boundary_quads = 0;
  std::array<ViolationSummary, kNumViolations> violations{};
  std::optional<PartitionSummary> partition;

  bool ok() const;
  std::size_t violation_count() const;
  /// "N violations: <kind> x <count> (first: ...); ..." or "ok".
  std::string summary() const;
};

/// Checks `mesh` (vertex orders of cell_tables.h). Deterministic; parallel over cells and faces.
MeshCheckResult check_hexdom(const HexDomMesh& mesh, const MeshCheckParams& params = {});

}  // namespace hexflow::kernels
