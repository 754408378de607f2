#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/kernels/frames/frame_field.h"
#include "hexflow/kernels/tetgen/tetrahedralize.h"

namespace hexflow::kernels {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TetMesh catalog_mesh(const std::string& name, double size) {
  return tetrahedralize_surface(datasets::make_model(name, size).surface, {}).mesh;
}

// Rotation angle between two frames, up to the cube symmetries.
double frame_angle(const Mat3& a, const Mat3& b) {
  const Mat3 m = a.transpose() * b;
  const Mat3 d = closest_cube_rotation(m).matrix().transpose() * m;
  return std::acos(std::clamp((d.trace() - 1) / 2, -1.0, 1.0));
}

// Smallest angle between a direction and any frame axis (either sign).
double axis_angle(const Mat3& q, const Vec3& n) {
  double best = 0;
  for (int a = 0; a < 3; ++a) best = std::max(best, std::abs(q.col(a).dot(n.normalized())));
  return std::acos(std::min(1.0, best));
}

TEST(FrameField, BoxFramesAreAxisAlignedAndRegular) {
  const TetMesh m = catalog_mesh("box", 0.25);
  const auto r = compute_frame_field(m, build_tet_adjacency(m), {});
  for (VertId v = 0; v < m.num_vertices(); ++v) EXPECT_LT(frame_angle(r.rotation[v], Mat3::Identity()), 0.5 * kDeg) << v;
  EXPECT_TRUE(r.singular_tets.empty());
  EXPECT_GT(r.num_locked_vertices, 0u);
  EXPECT_GT(r.num_normal_vertices, 0u);
  EXPECT_NEAR(r.size[0], average_edge_length(m), 1e-12);
}

TEST(FrameField, FramesRotateWithTheBox) {
  TetMesh m = catalog_mesh("box", 0.25);
  const Mat3 g = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (Vec3& p : m.points) p = g * p + Vec3(5, -2, 1);
  const auto r = compute_frame_field(m, build_tet_adjacency(m), {});
  for (VertId v = 0; v < m.num_vertices(); ++v) EXPECT_LT(frame_angle(r.rotation[v], g), 0.5 * kDeg) << v;
  EXPECT_TRUE(r.singular_tets.empty());
}

TEST(FrameField, EveryBoundaryVertexOfTheLBlockFollowsItsFaces) {
  const TetMesh m = catalog_mesh("lblock", 0.2);
  const TetAdjacency adj = build_tet_adjacency(m);
  const auto r = compute_frame_field(m, adj, {});
  std::size_t checked = 0;
  for (FacetId f = 0; f < adj.opposite.size(); ++f) {
    if (!adj.is_border(f)) continue;
    const Tet& t = m.tets[tet_of(f)];
    const auto& lv = kTetFacetVerts[local_of(f)];
    const Vec3 n = triangle_area_vector(m.points[t[lv[0]]], m.points[t[lv[1]]], m.points[t[lv[2]]]);
    for (auto k : lv) {
      EXPECT_LT(axis_angle(r.rotation[t[k]], n), 1 * kDeg) << "vertex " << t[k];
      ++checked;
    }
  }
  EXPECT_GT(checked, 0u);
}

TEST(FrameField, CylinderFramesFollowTheAxisAndTheRadius) {
  const TetMesh m = catalog_mesh("cylinder", 0.15);
  const auto r = compute_frame_field(m, build_tet_adjacency(m), {});
  std::size_t checked = 0;
  for (VertId v = 0; v < m.num_vertices(); ++v) {
    const Vec3& p = m.points[v];
    const double rho = std::hypot(p.x(), p.y());
    EXPECT_LT(axis_angle(r.rotation[v], Vec3::UnitZ()), 5 * kDeg) << v;
    // Away from the axis the frames are radial. Minimizing the energy splits the index-1
    // singular line of the purely radial field into four index-1/4 lines (the O-grid of a
    // hand-made hex mesh), so "away" means the outer 20% of the radius. Measured (worst angle
    // per radius band): h = 0.15: 4.3 degrees in [0.80, 0.85), 3.4 beyond, 6.9 in [0.75, 0.80);
    // h = 0.1: 3.9 in [0.75, 0.80), 5.1 in [0.70, 0.75).
    if (rho < 0.8) continue;
    EXPECT_LT(axis_angle(r.rotation[v], Vec3(p.x(), p.y(), 0)), 5 * kDeg) << v << " rho " << rho;
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

TEST(FrameField, ReportedEnergyAndSingularTetsMatchThePublicFunctions) {
  // compute_frame_field works on its own vertex graph and order; the results must be those of
  // the MeshEdges-based functions.
  const TetMesh m = catalog_mesh("cylinder", 0.15);
  const auto r = compute_frame_field(m, build_tet_adjacency(m), {});
  const MeshEdges e = build_mesh_edges(m);
  EXPECT_FALSE(r.singular_tets.empty());
  EXPECT_EQ(r.singular_tets, ff_singular_tets(m, e, edge_rotations(e, r.rotation)));
  EXPECT_NEAR(r.energy_final, frame_energy(e, r.rotation), 1e-9 * r.energy_final);
}

TEST(FrameField, OptimizationLowersTheEnergyOnEveryCatalogModel) {
  for (const auto& info : datasets::catalog()) {
    const TetMesh m = catalog_mesh(info.name, 0);
    const auto r = compute_frame_field(m, build_tet_adjacency(m), {});
    EXPECT_LE(r.energy_final, r.energy_initial) << info.name;
    if (r.energy_initial > 1e-6) {  // box and L-block: already optimal up to round-off
      EXPECT_LT(r.energy_final, r.energy_initial) << info.name;
    }
    RecordProperty(info.name + "_energy", std::to_string(r.energy_initial) + " -> " + std::to_string(r.energy_final));
  }
}

TEST(FrameField, IdenticalAtOneAndTwoThreads) {
  const TetMesh m = catalog_mesh("holed_box", 0.3);
  const TetAdjacency adj = build_tet_adjacency(m);
  FrameFieldResult a, b;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    a = compute_frame_field(m, adj, {});
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    b = compute_frame_field(m, adj, {});
  }
  ASSERT_EQ(a.rotation.size(), b.rotation.size());
  for (std::size_t v = 0; v < a.rotation.size(); ++v) EXPECT_EQ(a.rotation[v], b.rotation[v]) << v;
  EXPECT_EQ(a.singular_tets, b.singular_tets);
  EXPECT_EQ(a.energy_final, b.energy_final);
}

TEST(FrameField, SizeFieldIsUsedAndChecked) {
  const TetMesh m = datasets::make_structured_grid(3, 3, 3);
  const TetAdjacency adj = build_tet_adjacency(m);
  FrameFieldParams p;
  for (const Vec3& x : m.points) p.vertex_size.push_back(0.5 + x.x() / 3);
  const auto r = compute_frame_field(m, adj, p);
  EXPECT_EQ(r.size, p.vertex_size);
  EXPECT_NEAR(r.frame(5).col(0).norm(), p.vertex_size[5], 1e-12);
  p.vertex_size[7] = 0;
  EXPECT_THROW(compute_frame_field(m, adj, p), Error);
  p.vertex_size[7] = std::nan("");
  EXPECT_THROW(compute_frame_field(m, adj, p), Error);
  p.vertex_size.pop_back();
  EXPECT_THROW(compute_frame_field(m, adj, p), Error);
}

TEST(FrameField, SingularTetsFollowDefinitionTwo) {
  // Frames turning by 30 degrees per edge around the face 0-1-2: R_01 = R_12 = I but R_20 is
  // a quarter turn, so the face (and the tet) is singular; a constant field is not.
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}};
  const MeshEdges e = build_mesh_edges(m);
  std::vector<Mat3> rot(4, Mat3::Identity());
  EXPECT_TRUE(ff_singular_tets(m, e, edge_rotations(e, rot)).empty());
  rot[1] = Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitZ()).toRotationMatrix();
  rot[2] = Eigen::AngleAxisd(std::numbers::pi / 3, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_EQ(ff_singular_tets(m, e, edge_rotations(e, rot)), std::vector<TetId>{0});
}

}  // namespace
}  // namespace hexflow::kernels
