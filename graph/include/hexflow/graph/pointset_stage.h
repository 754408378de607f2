/// Stage 2 of the pipeline (paper §2): curl correction, PGP and extraction of the point set P
/// from the frame field, as three timed steps that share the mesh's edges and triangles.
#pragma once
#include <cstddef>
#include <filesystem>
#include <vector>

#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"
#include "hexflow/kernels/pointset/curl_correction.h"
#include "hexflow/kernels/pointset/extraction.h"
#include "hexflow/kernels/pointset/pgp.h"

namespace hexflow::graph {

struct PointSetOptions {
  double gamma = 0.35;          ///< curl-correction clamp (paper default); 0 disables it
  bool curl_correction = true;  ///< --no-curl-correction
  /// --curl-tolerance: relative residual of the curl-correction solve (kernels::CurlCorrectionParams).
  double curl_tolerance = kernels::CurlCorrectionParams{}.tolerance;
  kernels::CurlSolver curl_solver = kernels::CurlSolver::Cgmn;  ///< --curl-solver
  kernels::PgpParams pgp;
  kernels::ExtractionParams extraction;
  /// Also solve PGP on the uncorrected g, to report the PGP-singular tets without correction
  /// (one more PGP solve, before the correction is applied).
  bool compare_without_curl = false;
};

/// What the steps share: the mesh's combinatorics and the per-edge transport.
struct ParamSupport {
  const TetMesh& mesh;
  const TetAdjacency& adjacency;
  MeshEdges edges;
  kernels::MeshTriangles triangles;
  kernels::EdgeTransport transport;  ///< R_ij, g_ij (corrected once the curl step ran)
  std::vector<std::uint8_t> ff_singular;  ///< per triangle
  double mean_edge = 0;
};

struct PointSetStage {
  kernels::CurlCorrectionResult curl;
  kernels::PgpResult pgp;
  kernels::PointSet points;
  std::size_t ff_singular_triangles = 0, pgp_singular_triangles = 0;
  std::size_t ff_singular_tets = 0, pgp_singular_tets = 0;  ///< a tet counts as PGP-singular if
                                                            ///< FF-regular with a PGP-singular face
  /// PGP-singular tets when PGP runs on the uncorrected g (compare_without_curl), else -1.
  std::int64_t pgp_singular_tets_without_curl = -1;
  double seconds_curl = 0, seconds_pgp = 0, seconds_extraction = 0;
};

/// Edges, triangles, R_ij, g_ij and the FF-singular triangles. Checks the frames first.
ParamSupport prepare_param_support(const TetMesh& mesh, const TetAdjacency& adjacency,
                                   const kernels::FrameInput& frames);
/// The three steps, in this order (each fills its part of `out` and its time).
void run_curl_step(ParamSupport& s, const kernels::FrameInput& frames, const PointSetOptions& o, PointSetStage& out);
void run_pgp_step(const ParamSupport& s, const kernels::FrameInput& frames, const PointSetOptions& o, PointSetStage& out);
void run_extraction_step(const ParamSupport& s, const PointSetOptions& o, PointSetStage& out);

/// All of stage 2.
PointSetStage run_point_set_stage(const TetMesh& mesh, const TetAdjacency& adjacency,
                                  const kernels::FrameInput& frames, const PointSetOptions& options);

/// Tets that are FF-regular and have a PGP-singular face, for a parameterization (u, t).
std::size_t count_pgp_singular_tets(const ParamSupport& s, const std::vector<kernels::IVec3>& translation);

/// Writes P as VTK XML (.vtu, ASCII): one vertex cell per point, on_boundary and regular as
/// point data, for ParaView; atomically.
void write_point_set_vtu(const std::filesystem::path& path, const kernels::PointSet& points, bool force);

/// Writes P as text, one point per line: "x y z on_boundary regular" (17 significant digits),
/// atomically; `force` allows replacing an existing file.
void write_point_set(const std::filesystem::path& path, const kernels::PointSet& points, bool force);

}  // namespace hexflow::graph
