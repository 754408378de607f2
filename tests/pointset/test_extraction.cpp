// Extraction: exact lattice counts on structured cases, boundary tags, the singular-tet map
// choice, and determinism of the whole chain on a curved model with a real frame field.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <limits>
#include <numbers>
#include <set>

#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/kernels/frames/frame_field.h"
#include "hexflow/kernels/tetgen/tetrahedralize.h"
#include "pointset_fixture.h"

namespace hexflow::test {
namespace {

std::size_t count_flag(const kernels::PointSet& p, std::uint8_t flag) {
  std::size_t n = 0;
  for (auto f : p.flags) n += (f & flag) ? 1 : 0;
  return n;
}

TEST(Extraction, GridVerticesAtTheFrameSize) {
  Field f(datasets::make_structured_grid(4, 3, 2, 1.0), Eigen::Matrix3d::Identity(), 1.0);
  const ChainResult r = run_chain(f);
  const auto& p = r.points;
  ASSERT_EQ(p.points.size(), 5u * 4u * 3u);
  EXPECT_EQ(p.boundary_points, 5u * 4u * 3u - 3u * 2u * 1u);
  EXPECT_EQ(count_flag(p, kernels::kPointOnBoundary), p.boundary_points);
  EXPECT_EQ(p.singular_only_points, 0u);
  EXPECT_EQ(p.singular_tets, 0u);
  EXPECT_EQ(p.degenerate_tets + p.oversized_tets, 0u);
  // Each point is a grid vertex (integer coordinates), and all grid vertices are there.
  std::set<std::array<long, 3>> seen;
  for (const Vec3& x : p.points) {
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(x[d], std::round(x[d]), 1e-9);
    seen.insert({std::lround(x.x()), std::lround(x.y()), std::lround(x.z())});
  }
  EXPECT_EQ(seen.size(), p.points.size());
}

TEST(Extraction, HalfSizeFramesDoubleTheLatticeDensity) {
  Field f(datasets::make_structured_grid(4, 3, 2, 1.0), Eigen::Matrix3d::Identity(), 0.5);
  const ChainResult r = run_chain(f);
  EXPECT_EQ(r.points.points.size(), 9u * 7u * 5u);
  EXPECT_EQ(r.points.boundary_points, 9u * 7u * 5u - 7u * 5u * 3u);
}

TEST(Extraction, RotatedBoxGivesTheSameLattice) {
  const Eigen::Matrix3d q = rotation_about(Vec3(1, -2, 0.5), 0.9);
  TetMesh m = datasets::make_structured_grid(3, 3, 3, 0.5);
  for (Vec3& x : m.points) x = q * x + Vec3(10, -3, 7);
  Field f(std::move(m), q, 0.5);
  const ChainResult r = run_chain(f);
  EXPECT_EQ(r.points.points.size(), 4u * 4u * 4u);
  EXPECT_EQ(r.points.boundary_points, 4u * 4u * 4u - 2u * 2u * 2u);
}

TEST(Extraction, CoarserFramesThanTheMesh) {
  // Hexes of 2 mesh cells: every other grid vertex (the boundary locks keep u integer there).
  Field f(datasets::make_structured_grid(6, 4, 4, 0.25), Eigen::Matrix3d::Identity(), 0.5);
  const ChainResult r = run_chain(f);
  EXPECT_EQ(r.points.points.size(), 4u * 3u * 3u);
}

TEST(Extraction, SingularTetsStillGiveTheLattice) {
  // Every facet flagged singular: each tet takes the map of largest volume among its four; on a
  // consistent parameterization they all agree, so the lattice is unchanged, every point
  // flagged as found only by singular tets.
  Field f(datasets::make_structured_grid(2, 2, 2, 1.0), Eigen::Matrix3d::Identity(), 1.0);
  ChainResult r = run_chain(f);
  std::vector<std::uint8_t> all(f.mesh.tets.size(), 0xF);
  const kernels::Parameterization param{r.transport, r.pgp.translation, r.pgp.u, all};
  const auto p = kernels::extract_points(f.mesh, f.adjacency, f.edges, param, 1.0, {});
  EXPECT_EQ(p.points.size(), 27u);
  EXPECT_EQ(p.singular_tets, f.mesh.tets.size());
  EXPECT_EQ(p.singular_only_points, 27u);
}

TEST(Extraction, CylinderPointSetIsDeterministicAndOnTheBoundary) {
  const auto model = datasets::make_model("cylinder", 0.25);
  const TetMesh mesh = kernels::tetrahedralize_surface(model.surface, {}).mesh;
  const TetAdjacency adj = build_tet_adjacency(mesh);
  kernels::FrameFieldParams fp;
  fp.size = 0.2;
  const auto ff = kernels::compute_frame_field(mesh, adj, fp);
  auto run = [&](int threads) {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    Field f(mesh, Eigen::Matrix3d::Identity(), 0.2);
    f.rotation = ff.rotation;
    f.size = ff.size;
    return run_chain(f).points;
  };
  const kernels::PointSet one = run(1), two = run(2);
  ASSERT_EQ(one.points.size(), two.points.size());
  for (std::size_t k = 0; k < one.points.size(); ++k) {
    ASSERT_EQ(one.points[k], two.points[k]) << "point " << k;
    ASSERT_EQ(one.flags[k], two.flags[k]);
  }
  // A lattice of spacing h clipped by the solid, boundary included, has about
  // V/h^3 + A/(2 h^2) + L/(4 h) points (A the area, L the length of the sharp edges).
  const double h = 0.2, area = model.exact_area, sharp = 2 * 2 * std::numbers::pi;
  const double expected = model.exact_volume / (h * h * h) + area / (2 * h * h) + sharp / (4 * h);
  EXPECT_GT(static_cast<double>(one.points.size()), 0.95 * expected);
  EXPECT_LT(static_cast<double>(one.points.size()), 1.05 * expected);
  EXPECT_LT(one.singular_only_points, one.points.size() / 10);  // only around the singular lines
  // Merged: no two points closer than the smallest local merge tolerance / sqrt(3) (brute force).
  double shortest = std::numeric_limits<double>::infinity();
  for (const Tet& c : mesh.tets) {
    double len = 0;
    for (const auto& [a, b] : kTetEdges) len += (mesh.points[c[a]] - mesh.points[c[b]]).norm();
    shortest = std::min(shortest, len / 6);
  }
  const double merge = 1e-2 * shortest / std::sqrt(3.0);
  for (std::size_t a = 0; a < one.points.size(); ++a)
    for (std::size_t b = a + 1; b < one.points.size(); ++b) ASSERT_GT((one.points[a] - one.points[b]).norm(), merge);
  // Boundary points lie on the input surface; the others are inside.
  std::size_t on = 0;
  for (std::size_t k = 0; k < one.points.size(); ++k) {
    const Vec3& x = one.points[k];
    const double r = std::hypot(x.x(), x.y());
    EXPECT_LT(r, 1 + 1e-3 * h);  // the face tolerance lets a point sit just outside a facet
    EXPECT_GT(x.z(), -1e-3 * h);
    EXPECT_LT(x.z(), 2 + 1e-3 * h);
    if (one.flags[k] & kernels::kPointOnBoundary) {
      ++on;
      // On the faceted wall or a cap: the distance to the mesh boundary is ~0.
      const bool cap = std::abs(x.z()) < 1e-9 || std::abs(x.z() - 2) < 1e-9;
      if (!cap) {
        EXPECT_GT(r, std::cos(std::numbers::pi / 16) - 1e-9);  // beyond the facets' inscribed radius
      }
    }
  }
  EXPECT_EQ(on, one.boundary_points);
  EXPECT_GT(on, 100u);
}

}  // namespace
}  // namespace hexflow::test
