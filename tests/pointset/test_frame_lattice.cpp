// Stage 2 on computed frame fields: exact lattices on boxes and the L-block (also moved and
// rotated), and the curl correction never adding PGP-singular tets on the catalog models.
#include <gtest/gtest.h>

#include <set>

#include "hexflow/datasets/catalog.h"
#include "hexflow/graph/pointset_stage.h"
#include "hexflow/kernels/frames/frame_field.h"
#include "hexflow/kernels/tetgen/tetrahedralize.h"
#include "pointset_fixture.h"

namespace hexflow::test {
namespace {

struct Solved {
  TetMesh mesh;
  graph::PointSetStage stage;
};

Solved solve(TriSurface surface, double h, bool compare = false, double frame_tolerance = 0) {
  Solved s;
  s.mesh = kernels::tetrahedralize_surface(surface, {}).mesh;
  const TetAdjacency adj = build_tet_adjacency(s.mesh);
  kernels::FrameFieldParams fp;
  fp.size = h;
  if (frame_tolerance > 0) fp.cg_tolerance = fp.round_cg_tolerance = frame_tolerance;
  const auto ff = kernels::compute_frame_field(s.mesh, adj, fp);
  graph::PointSetOptions o;
  o.compare_without_curl = compare;
  s.stage = graph::run_point_set_stage(s.mesh, adj, {ff.rotation, ff.size}, o);
  return s;
}

// Every point is within 1e-6 h of the lattice origin + h Z^3 in the frame q; no two coincide.
void expect_lattice(const kernels::PointSet& p, const Eigen::Matrix3d& q, const Vec3& origin, double h) {
  std::set<std::array<long, 3>> seen;
  for (const Vec3& x : p.points) {
    const Vec3 c = q.transpose() * (x - origin) / h;
    for (int d = 0; d < 3; ++d) ASSERT_NEAR(c[d], std::round(c[d]), 1e-6) << x.transpose();
    seen.insert({std::lround(c.x()), std::lround(c.y()), std::lround(c.z())});
  }
  EXPECT_EQ(seen.size(), p.points.size());
}

TEST(FrameLattice, BoxIsItsLatticeWithTheComputedField) {
  const Solved s = solve(datasets::make_model("box", 0.25).surface, 0.25);
  EXPECT_EQ(s.stage.points.points.size(), 9u * 5u * 5u);
  EXPECT_EQ(s.stage.ff_singular_tets + s.stage.pgp_singular_tets, 0u);
  expect_lattice(s.stage.points, Eigen::Matrix3d::Identity(), Vec3::Zero(), 0.25);
}

TEST(FrameLattice, MovedAndRotatedBoxGivesTheMovedLattice) {
  const Eigen::Matrix3d q = rotation_about(Vec3(0.3, -1, 2), 1.1);
  const Vec3 t(1e3, -20, 7.5);
  TriSurface box = datasets::make_model("box", 0.25).surface;
  for (Vec3& x : box.points) x = q * x + t;
  // The rotated field is only as exact as the frame solver's tolerance (1e-5 by default gives
  // points within ~3e-5 h): ask for 1e-10 here.
  const Solved s = solve(box, 0.25, false, 1e-10);
  EXPECT_EQ(s.stage.points.points.size(), 9u * 5u * 5u);
  EXPECT_EQ(s.stage.ff_singular_tets + s.stage.pgp_singular_tets, 0u);
  expect_lattice(s.stage.points, q, t, 0.25);
}

TEST(FrameLattice, LBlockIsItsLattice) {
  // 2 x 2 x 1 minus the unit corner x, y > 1: 9 x 9 x 5 lattice points minus 4 x 4 x 5.
  const Solved s = solve(datasets::make_model("lblock", 0.25).surface, 0.25);
  EXPECT_EQ(s.stage.points.points.size(), 9u * 9u * 5u - 4u * 4u * 5u);
  expect_lattice(s.stage.points, Eigen::Matrix3d::Identity(), Vec3::Zero(), 0.25);
}

TEST(FrameLattice, CurlCorrectionNeverAddsPgpSingularTets) {
  for (const auto& m : datasets::catalog()) {
    const double h = m.default_size;
    const Solved s = solve(datasets::make_model(m.name, h).surface, h, true);
    ASSERT_GE(s.stage.pgp_singular_tets_without_curl, 0);
    EXPECT_LE(s.stage.pgp_singular_tets, static_cast<std::size_t>(s.stage.pgp_singular_tets_without_curl)) << m.name;
    std::printf("%-10s tets %zu: PGP-singular tets %lld without curl correction, %zu with; FF-singular %zu\n",
                m.name.c_str(), s.mesh.tets.size(), static_cast<long long>(s.stage.pgp_singular_tets_without_curl),
                s.stage.pgp_singular_tets, s.stage.ff_singular_tets);
  }
}

}  // namespace
}  // namespace hexflow::test
