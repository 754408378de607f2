/// The whole method as a oneTBB flow graph (paper Fig. 1): one node per stage, edges carrying
/// the stage data, the boundary extraction running beside the frame field and PGP. The graph
/// owns the stage timing: every stage is timed the same way, by the node that runs it.
#pragma once
#include <array>
#include <filesystem>
#include <functional>
#include <string>

#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/graph/pointset_stage.h"
#include "hexflow/graph/tet_input.h"
#include "hexflow/kernels/check/mesh_check.h"
#include "hexflow/kernels/frames/frame_field.h"
#include "hexflow/kernels/recombine/recombine.h"
#include "hexflow/kernels/remesh/constrained_delaunay.h"
#include "hexflow/kernels/remesh/remesh.h"

namespace hexflow::graph {

enum class Stage : int {
  TetInput,        ///< read (and tetrahedralize) the input, validate, adjacency
  Boundary,        ///< extract and check dT, build its search tree (beside the frame field and PGP)
  FrameField,
  CurlCorrection,  ///< with the edge transport R_ij, g_ij
  Pgp,
  PointSet,        ///< extraction + dedup
  Refinement,      ///< restricted Delaunay of P on dT + Hausdorff refinement
  TPrime,          ///< constrained Delaunay T'
  Matching,
  Selection,
  Assembly,        ///< the hex-dominant mesh from the selection, its statistics
  Output,          ///< the file (to a temporary name; renamed once the check passed)
  Check,           ///< kernels/check on the mesh, beside the writing
};
inline constexpr int kNumStages = 13;
/// Stable names (report keys, progress lines).
const char* stage_name(Stage s);

struct PipelineOptions {
  TetInputOptions input;
  /// Target hex edge; <= 0: the mean edge of the input tets, or a coarse surface's default
  /// (TetInput::default_size, TetInputOptions::surface_default_size_tets).
  double size = 0;
  std::string size_field;  ///< 'linear:x|y|z:H0:H1' or a file (overrides size)
  PointSetOptions pointset;
  double epsilon = 0.2;    ///< Hausdorff target, x the mean target size
  kernels::RecombineParams recombine;
  std::filesystem::path output;    ///< written by the Output node (by extension); empty: none
  std::filesystem::path dump_dir;  ///< every intermediate when not empty
  bool force = false;              ///< overwrite existing output / dump files
  /// The output's own volume against T' (relative): a guard on the cells' geometry in the file.
  /// The exact test is the partition check (every tet of T' in exactly one cell, each cell tiled
  /// by its tets: the cells as unions of tets have T's volume to 1e-9). Warped quads (on the boundary, and against two
  /// triangles inside) are measured by their centroid fans, not by T's triangles: the output
  /// comes out below T' by up to 0.41% on the shared datasets (bone, grayloc), 0.02-0.13% on
  /// the catalog; 2% leaves room for pyramid-heavy parts without hiding a missing cell.
  double check_volume_tolerance = 2e-2;
  /// The output's volume against the input solid's (relative; `hexflow check --ref`'s default).
  double check_input_volume_tolerance = 5e-2;
  /// > 0: stop with ResourceError when the estimate for the input (after reading it) or the
  /// process's resident memory after any stage exceeds this many bytes.
  std::size_t max_memory_bytes = 0;
  /// Called when a stage begins (seconds < 0) and ends (its wall time); from the node's thread,
  /// possibly concurrently for Boundary and the stages beside it.
  std::function<void(Stage, double seconds)> on_stage;
};

struct PipelineResult {
  TetInput input;  ///< renumbered along a Morton curve (input.file_vertex maps back to the file)
  std::size_t boundary_triangles = 0;
  kernels::FrameFieldResult field;
  PointSetStage pointset;
  kernels::RemeshResult remesh;
  kernels::TPrimeResult tprime;  ///< renumbered along a Morton curve after TetGen (source_point follows)
  std::size_t candidates = 0, selected = 0;
  kernels::RecombineResult recombined;
  kernels::MeshCheckResult check;    ///< of the output mesh (against T' as a partition of its tets)
  double tprime_volume = 0;
  double input_avg_edge = 0;
  std::size_t peak_memory_bytes = 0; ///< the process's peak resident set at the end (getrusage)
  std::vector<std::string> hex_template_names;
  double target_size = 0;  ///< mean frame size
  std::array<double, kNumStages> seconds{};  ///< wall time per Stage
  double total_seconds = 0;                  ///< of the whole graph
};

/// Peak memory of a run on `tets` input tets, an upper estimate from measured runs (base plus
/// ~1 KB per input tet: 170-370 MiB peak at 0.1-0.5 M tets on the catalog and the shared
/// datasets, see bench/RESULTS.md).
std::size_t estimated_peak_bytes(std::size_t tets);

/// Runs the graph on `input`. Throws the first stage's error (InputError, GeometryError, ...);
/// GeometryError naming the violations if the output fails its check (the file is then not
/// written; with a dump folder it is kept there as unchecked_output.<ext>).
PipelineResult run_pipeline(const std::filesystem::path& input, const PipelineOptions& options);

}  // namespace hexflow::graph
