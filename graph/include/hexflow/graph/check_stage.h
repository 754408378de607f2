/// `hexflow check` as a function: read a hex-dominant mesh, validate it (kernels/check), compare
/// its volume and its boundary with a reference input (tet mesh or closed surface), and check
/// that it partitions the tet mesh it was recombined from.
#pragma once
#include <filesystem>
#include <optional>

#include "hexflow/engine/surface_mesh.h"
#include "hexflow/kernels/check/mesh_check.h"
#include "hexflow/kernels/check/surface_distance.h"

namespace hexflow::graph {

struct CheckOptions {
  std::filesystem::path reference;  ///< empty: no volume or boundary comparison
  double volume_tolerance = 0.05;   ///< relative; the border is within epsilon h of the input
  /// The boundary must lie within epsilon x size of the reference's and the reference's within
  /// that of it (Hausdorff, sampled at that spacing). size <= 0: the reference's average edge
  /// length, which is `hexflow mesh`'s default size for a tet-mesh input. Enforced when
  /// `enforce_distance` or when `tets` is given (then the boundary measured is T's border, the
  /// surface the refinement bounded); otherwise the distances are only measured: the quads'
  /// warp (fanned from their centroids) adds to them, 10-20% on coarse parts.
  double epsilon = 0.2;
  double size = 0;
  bool enforce_distance = false;
  /// The tet mesh the cells were recombined from (`hexflow mesh --dump DIR` writes DIR/tprime.mesh):
  /// check that the cells partition it. Empty: no partition check.
  std::filesystem::path tets;
};

struct CheckRun {
  kernels::MeshCheckResult result;
  std::optional<double> reference_volume;
  std::optional<kernels::SurfaceDistances> distances;  ///< boundary against the reference's
  double max_distance = 0;                             ///< epsilon x size, when distances are set
  /// 2 x the larger of the size and the mesh's mean edge: the bound when max_distance is not
  /// enforced.
  double gross_distance = 0;
  bool boundary_of_tets = false;  ///< distances of T's border (with --tets), else of the cells' faces
  bool distance_enforced = false;
  double seconds = 0;
};

/// Throws InputError for unreadable files and for a mesh without cells (nothing to validate).
CheckRun check_mesh_file(const std::filesystem::path& mesh, const CheckOptions& options);

/// A reference input: its volume (the sum of a tet mesh's cells, or the volume a closed,
/// consistently oriented surface encloses), its boundary surface, its average edge length and the
/// size `hexflow mesh` takes for it by default (a CAD export's: coarse_surface_default_size).
/// Throws InputError naming the file otherwise.
struct Reference {
  double volume = 0;
  TriSurface boundary;
  double average_edge = 0;
  double default_size = 0;
};
Reference read_reference(const std::filesystem::path& path);

}  // namespace hexflow::graph
