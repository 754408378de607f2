#include "pointset_fixture.h"

#include "hexflow/kernels/pointset/param_singularities.h"

namespace hexflow::test {

Field::Field(TetMesh m, const Eigen::Matrix3d& q, double h)
    : mesh(std::move(m)),
      adjacency(build_tet_adjacency(mesh)),
      edges(build_mesh_edges(mesh)),
      tris(kernels::build_mesh_triangles(mesh, adjacency, edges)),
      rotation(mesh.points.size(), q),
      size(mesh.points.size(), h) {}

ChainResult run_chain(const Field& f, double gamma) {
  using namespace kernels;
  ChainResult r;
  r.transport = compute_edge_transport(f.mesh.points, f.edges, f.frames());
  r.ff = ff_singular_triangles(f.tris, r.transport.rotation);
  CurlCorrectionParams cp;
  cp.gamma = gamma;
  r.curl = compute_curl_correction(f.mesh.points, f.edges, f.tris, f.frames(), r.transport, r.ff, cp);
  apply_curl_correction(r.transport, r.curl);
  r.pgp = compute_pgp(f.mesh.points, f.edges, f.tris, f.frames(), r.transport, {});
  r.pgp_singular = pgp_singular_triangles(f.tris, r.transport.rotation, r.pgp.translation, r.ff);
  std::vector<std::uint8_t> singular(r.ff.size());
  for (std::size_t t = 0; t < singular.size(); ++t) singular[t] = r.ff[t] | r.pgp_singular[t];
  const std::vector<std::uint8_t> mask = singular_facet_mask(f.tris, f.mesh.tets.size(), singular);
  const Parameterization param{r.transport, r.pgp.translation, r.pgp.u, mask};
  r.points = extract_points(f.mesh, f.adjacency, f.edges, param, mean_edge_length(f.edges, f.mesh.points), {});
  return r;
}

Eigen::Matrix3d rotation_about(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

}  // namespace hexflow::test
