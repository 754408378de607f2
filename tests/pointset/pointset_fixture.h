// Shared set-up of the point-set tests: a tet mesh with its edges, triangles and a frame field,
// and the whole stage-2 chain run on it.
#pragma once
#include <Eigen/Geometry>
#include <vector>

#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"
#include "hexflow/kernels/pointset/curl_correction.h"
#include "hexflow/kernels/pointset/extraction.h"
#include "hexflow/kernels/pointset/pgp.h"

namespace hexflow::test {

struct Field {
  TetMesh mesh;
  TetAdjacency adjacency;
  MeshEdges edges;
  kernels::MeshTriangles tris;
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<double> size;

  Field(TetMesh m, const Eigen::Matrix3d& q, double h);
  kernels::FrameInput frames() const { return {rotation, size}; }
};

struct ChainResult {
  kernels::EdgeTransport transport;
  kernels::CurlCorrectionResult curl;
  kernels::PgpResult pgp;
  std::vector<std::uint8_t> ff, pgp_singular;
  kernels::PointSet points;
};

/// frame field -> (curl correction) -> PGP -> extraction.
ChainResult run_chain(const Field& f, double gamma = 0.35);

/// A rotation by `angle` radians about `axis`.
Eigen::Matrix3d rotation_about(const Vec3& axis, double angle);

}  // namespace hexflow::test
