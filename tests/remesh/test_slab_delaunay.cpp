// The slab-parallel Delaunay tetrahedralization against one TetGen run of the same points: the
// same tets (the triangulation of points in general position is unique), at any thread count;
// and the restricted Delaunay triangulation built on it, with its far corners, against one
// built on the seeds alone.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cmath>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/surface_samples.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"
#include "remesh/restricted_delaunay.h"
#include "remesh/slab_delaunay.h"
#include "remesh_test_support.h"
#include "tetgen/tetgen_adapter.h"

namespace hexflow {
namespace {

using kernels::detail::slab_delaunay;

std::vector<Tet> canonical(std::vector<Tet> tets) {
  for (Tet& t : tets) std::sort(t.begin(), t.end());
  std::sort(tets.begin(), tets.end());
  return tets;
}

// As the refinement's seeds are: moved by a hash of their index, 1e-6 of the spacing.
std::vector<Vec3> jittered(std::vector<Vec3> pts, double amplitude) {
  for (std::size_t i = 0; i < pts.size(); ++i)
    pts[i] += amplitude * Vec3(test::hash_unit(i, 11), test::hash_unit(i, 12), test::hash_unit(i, 13));
  return pts;
}

// Eight far corners, as the refinement adds them: the hull is theirs.
std::vector<Vec3> with_corners(std::vector<Vec3> pts) {
  const BoundingBox box = bounding_box(pts);
  const double diagonal = box.diagonal();
  for (std::uint64_t k = 0; k < 8; ++k) {
    const Vec3 sign((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    pts.push_back(0.5 * (box.min + box.max) + sign.cwiseProduct(0.5 * box.extent() + Vec3::Constant(2 * diagonal)) +
                  0.05 * diagonal * Vec3(test::hash_unit(k, 21), test::hash_unit(k, 22), test::hash_unit(k, 23)));
  }
  return pts;
}

void expect_same_as_one_run(const std::vector<Vec3>& pts, std::size_t slabs, bool expect_merge, std::size_t shared = 0) {
  const kernels::detail::SlabDelaunay d = slab_delaunay(pts, slabs, shared);
  const std::vector<Tet> reference = canonical(kernels::detail::run_tetgen_delaunay(pts));
  EXPECT_EQ(d.slabs, slabs);
  if (expect_merge) {
    EXPECT_EQ(d.fallback, nullptr) << d.fallback << " (" << d.merged_points << " of " << pts.size() << " points)";
    EXPECT_GT(d.merged_points, 0u);
    EXPECT_LT(2 * d.merged_points, pts.size());
  }
  ASSERT_EQ(d.tets.size(), reference.size());
  EXPECT_TRUE(canonical(d.tets) == reference);
  // Positively oriented, and the adjacency is of these tets.
  TetMesh m{pts, d.tets};
  EXPECT_EQ(orient_tets_positive(m), 0u);
  EXPECT_EQ(d.adjacency.opposite.size(), 4 * d.tets.size());
  EXPECT_EQ(d.adjacency.num_nonmanifold_facets, 0u);
}

TEST(SlabDelaunay, RandomPointsInACube) {
  std::vector<Vec3> pts;
  for (std::uint64_t i = 0; i < 20000; ++i) pts.emplace_back(test::hash_unit(i, 1), test::hash_unit(i, 2), test::hash_unit(i, 3));
  expect_same_as_one_run(pts, 4, true);
}

// Points on a sphere, jittered (exactly on it, every tet has the same circumsphere: the
// degenerate case the refinement's jitter rules out).
std::vector<Vec3> sphere_points(std::size_t n) {
  std::vector<Vec3> pts;
  for (std::uint64_t i = 0; i < n; ++i) {
    const Vec3 d(test::hash_unit(i, 1), test::hash_unit(i, 2), test::hash_unit(i, 3));
    if (d.norm() > 1e-3) pts.push_back(d.normalized());
  }
  return jittered(pts, 1e-7);
}

TEST(SlabDelaunay, PointsOnASphere) {
  // Every point on the hull: the slabs' hull facets are mostly the whole hull's.
  expect_same_as_one_run(sphere_points(20000), 3, true);
}

TEST(SlabDelaunay, PointsOnASphereWithFarCorners) {
  expect_same_as_one_run(with_corners(sphere_points(20000)), 3, true, 8);
}

TEST(SlabDelaunay, JitteredGridOnABoxSurface) {
  // Grid points on flat faces, moved 1e-6 of their spacing: the near-flat tets across the faces
  // have near-plane circumspheres, decided without a centre.
  std::vector<Vec3> pts;
  const int nx = 60, ny = 30, nz = 30;
  const double hs = 1.0 / 30;
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j)
      for (int k = 0; k <= nz; ++k)
        if (i == 0 || i == nx || j == 0 || j == ny || k == 0 || k == nz) pts.emplace_back(i * hs, j * hs, k * hs);
  expect_same_as_one_run(jittered(pts, 1e-6 * hs), 4, false);
  expect_same_as_one_run(with_corners(jittered(pts, 1e-6 * hs)), 4, true, 8);
}

TEST(SlabDelaunay, SamplesOfACatalogPart) {
  // A non-convex part with holes: interior tets with large circumspheres cross the cuts.
  const TriSurface s = datasets::make_model("engine_block", 0).surface;
  const double spacing = 0.01 * bounding_box(s.points).diagonal();
  std::vector<Vec3> pts = sample_triangles(s.points, s.tris, spacing);
  ASSERT_GT(pts.size(), 20000u);
  expect_same_as_one_run(with_corners(jittered(pts, 1e-6 * spacing)), 5, true, 8);
}

TEST(SlabDelaunay, TheSameTetsAtOneAndTwoThreads) {
  // Overlapping TetGen runs shuffle each other's insertion order (rand()): the tets' order may
  // differ, the tets may not.
  std::vector<Vec3> pts = sphere_points(20000);
  for (Vec3& p : pts) p = p.cwiseProduct(Vec3(3, 1, 1));
  std::vector<Tet> one, two;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    const auto d = slab_delaunay(pts, 4);
    ASSERT_EQ(d.fallback, nullptr) << d.fallback;  // the merge itself, not one run
    one = canonical(d.tets);
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    for (int rep = 0; rep < 3; ++rep) {
      const auto d = slab_delaunay(pts, 4);
      ASSERT_EQ(d.fallback, nullptr) << d.fallback;
      EXPECT_GT(d.merged_points, 0u);
      two = canonical(d.tets);
      EXPECT_TRUE(one == two) << "run " << rep;
    }
  }
}

TEST(RestrictedDelaunay, TheSameTrianglesInTheSameOrderAtAnySlabCount) {
  // One slab at 1 thread, two at 2: the restricted triangles and their dual tets' centres agree.
  const TriSurface s = datasets::make_model("engine_block", 0).surface;
  const kernels::detail::SolidClassifier solid(s);
  const double spacing = 0.01 * bounding_box(s.points).diagonal();
  const std::vector<Vec3> seeds = sample_triangles(s.points, s.tris, spacing);
  ASSERT_GT(seeds.size(), 2 * 20000u);
  kernels::detail::RestrictedDelaunay one, two;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    one = kernels::detail::restricted_delaunay(seeds, solid, 1e-6 * spacing);
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    two = kernels::detail::restricted_delaunay(seeds, solid, 1e-6 * spacing);
  }
  EXPECT_EQ(one.delaunay_slabs, 1u);
  EXPECT_EQ(two.delaunay_slabs, std::min<std::size_t>(2, oneapi::tbb::this_task_arena::max_concurrency()));
  EXPECT_EQ(two.delaunay_fallback, nullptr);
  ASSERT_GT(one.tris.size(), 0u);
  ASSERT_TRUE(one.tris == two.tris);
  for (std::size_t i = 0; i < one.tris.size(); ++i) {
    ASSERT_EQ(one.centres[one.tri_inner[i]], two.centres[two.tri_inner[i]]) << i;
    ASSERT_EQ(one.tri_outer[i] == kInvalid, two.tri_outer[i] == kInvalid) << i;
    if (one.tri_outer[i] != kInvalid) {
      ASSERT_EQ(one.centres[one.tri_outer[i]], two.centres[two.tri_outer[i]]) << i;
    }
  }
}

TEST(RestrictedDelaunay, TheFarCornersChangeNoRestrictedFacet) {
  // Reference: the jittered seeds alone in one TetGen run, each tet labelled by its circumcentre
  // (computed as restricted_delaunay does, from the vertices in index order), the facets between
  // an inside tet and an outside one or the hull.
  const TriSurface s = datasets::make_model("engine_block", 0).surface;
  const kernels::detail::SolidClassifier solid(s);
  const double spacing = 0.02 * bounding_box(s.points).diagonal(), jitter = 1e-6 * spacing;
  const std::vector<Vec3> seeds = sample_triangles(s.points, s.tris, spacing);
  TetMesh m;
  for (std::size_t i = 0; i < seeds.size(); ++i) m.points.push_back(seeds[i] + kernels::detail::jitter_offset(i, jitter));
  m.tets = kernels::detail::run_tetgen_delaunay(m.points);
  orient_tets_positive(m);
  const TetAdjacency adj = build_tet_adjacency(m);
  std::vector<std::uint8_t> inside(m.tets.size());
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    Tet c = m.tets[t];
    std::sort(c.begin(), c.end());
    const Vec3 a = m.points[c[0]], u = m.points[c[1]] - a, v = m.points[c[2]] - a, w = m.points[c[3]] - a;
    const double det = 2.0 * u.dot(v.cross(w));
    const Vec3 x = a + (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v)) / det;
    inside[t] = solid.inside(x) ? 1 : 0;
  }
  std::vector<Tri> reference;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (unsigned lf = 0; lf < 4 && inside[t]; ++lf) {
      const FacetId g = adj.opposite[facet_of(static_cast<TetId>(t), lf)];
      if (g != kBorder && inside[tet_of(g)]) continue;
      const auto& fv = kTetFacetVerts[lf];
      Tri f{m.tets[t][fv[0]], m.tets[t][fv[1]], m.tets[t][fv[2]]};
      std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
      reference.push_back(f);
    }
  std::sort(reference.begin(), reference.end());
  const auto r = kernels::detail::restricted_delaunay(seeds, solid, jitter);
  ASSERT_GT(reference.size(), 1000u);
  EXPECT_EQ(r.points.size(), seeds.size() + 8);
  EXPECT_TRUE(r.tris == reference) << r.tris.size() << " restricted facets against " << reference.size();
  for (index_t o : r.tri_outer) EXPECT_NE(o, kInvalid);  // the corners' tets close every hull ray
}

TEST(SlabDelaunay, FewPointsOrOneSlabAreOneRun) {
  std::vector<Vec3> pts;
  for (std::uint64_t i = 0; i < 100; ++i) pts.emplace_back(test::hash_unit(i, 1), test::hash_unit(i, 2), test::hash_unit(i, 3));
  const auto d = slab_delaunay(pts, 4);
  EXPECT_EQ(d.slabs, 1u);
  EXPECT_TRUE(canonical(d.tets) == canonical(kernels::detail::run_tetgen_delaunay(pts)));
  ASSERT_TRUE(kernels::detail::tetgen_runs_concurrently());  // hexflow's exactinit() took TetGen's place
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_EQ(kernels::detail::delaunay_slabs(100000), 1u);
  }
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
  const std::size_t two = std::min<std::size_t>(2, oneapi::tbb::this_task_arena::max_concurrency());
  EXPECT_EQ(kernels::detail::delaunay_slabs(1000), 1u);
  EXPECT_EQ(kernels::detail::delaunay_slabs(100000), two);
}

}  // namespace
}  // namespace hexflow
