/// Tet meshes of catalog models at a requested size or tet count (TetGen through the kernels'
/// adapter): what `hexflow gen` writes for volume formats, and what benchmarks mesh.
#pragma once
#include <cstddef>
#include <string_view>
#include <vector>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::datasets {

struct ModelTetsParams {
  /// Target edge length (<= 0: the model's default). Ignored when target_tets > 0.
  double size = 0;
  /// > 0: search the size whose TetGen mesh has this many tets (see make_model_tets).
  std::size_t target_tets = 0;
  /// The search stops at the first mesh within this relative distance of target_tets ...
  double search_tolerance = 0.08;
  /// ... and fails (GeometryError) if after max_runs TetGen runs none is within this one.
  double accept_tolerance = 0.2;
  int max_runs = 6;
  /// TetGen's radius-edge bound (the tetrahedralize subcommand's --quality).
  double radius_edge_ratio = 1.414;
};

struct ModelTetsRun {
  double size;
  std::size_t tets;
};

struct ModelTets {
  ModelSurface model;  ///< the surface that was tetrahedralized
  TetMesh mesh;        ///< positively oriented TetGen tets
  double size = 0;     ///< target edge length of the returned mesh
  std::vector<ModelTetsRun> runs;  ///< every TetGen run of the search, in order (one without target_tets)
};

/// Calibration of the size search: a quality TetGen mesh (radius-edge 1.414, volume bound of
/// the regular tet of edge h) of a solid of volume V has about V / (kTetVolumeFactor h^3) tets.
/// Measured on the catalog (see datasets/README.md); the search corrects it per model.
inline constexpr double kTetVolumeFactor = 0.021;
/// The first size tried for `tets` tets of a solid of volume `volume`.
double size_for_tets(double volume, std::size_t tets);

/// Surface of `name` at the size, tetrahedralized with TetGen at target edge = size. With
/// target_tets > 0: runs at size_for_tets(reference volume, target), then corrects the size from
/// the measured counts (count ~ size^-b, b fitted from the last two runs, 3 for the first
/// correction); targets above 400 k first calibrate on a 150 k-tet run. Deterministic.
/// Throws UsageError (unknown model), GeometryError (target not reached), InternalError.
ModelTets make_model_tets(std::string_view name, const ModelTetsParams& params);

/// The same for a given closed surface (a file's), tetrahedralized as it is (TetGen splits its
/// triangles only where the size asks for it): at params.size (<= 0: the surface's average
/// edge), or with target_tets > 0 by the same size search, on the surface's enclosed volume.
/// `model` holds the surface and that volume (no exact area). Throws GeometryError if the
/// surface does not bound a solid or the target is not reached.
ModelTets make_surface_tets(const TriSurface& surface, const ModelTetsParams& params);

}  // namespace hexflow::datasets
