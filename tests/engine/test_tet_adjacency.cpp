#include <gtest/gtest.h>

#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <random>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/tet_adjacency.h"
#include "support/shuffled_mesh.h"

namespace hexflow {
namespace {

// A structured grid renumbered at random with a fraction of its tets removed (borders).
TetMesh random_mesh(unsigned seed, double keep) {
  return test::shuffled_mesh(datasets::make_structured_grid(4, 3, 3, 1.0, Vec3::Zero(),
                                                            seed % 2 ? datasets::CubeSplit::Kuhn6 : datasets::CubeSplit::Alternating5),
                             seed, keep);
}

std::array<index_t, 3> sorted_facet(const TetMesh& m, FacetId f) {
  const Tet& t = m.tets[tet_of(f)];
  std::array<index_t, 3> v;
  for (int k = 0; k < 3; ++k) v[k] = t[kTetFacetVerts[local_of(f)][k]];
  std::sort(v.begin(), v.end());
  return v;
}

// O(F^2) reference: the facets with the same vertex set.
std::vector<FacetId> brute_force_opposite(const TetMesh& m) {
  const FacetId nf = 4 * m.num_tets();
  std::vector<FacetId> opp(nf, kBorder);
  for (FacetId f = 0; f < nf; ++f) {
    std::vector<FacetId> same;
    for (FacetId g = 0; g < nf; ++g)
      if (g != f && sorted_facet(m, f) == sorted_facet(m, g)) same.push_back(g);
    if (same.size() == 1) opp[f] = same[0];
    else if (same.size() > 1) opp[f] = kNonManifold;
  }
  return opp;
}

TEST(TetAdjacency, MatchesBruteForceOnRandomMeshes) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const TetMesh m = random_mesh(seed, seed <= 2 ? 1.0 : 0.7);
    const TetAdjacency adj = build_tet_adjacency(m);
    EXPECT_EQ(adj.opposite, brute_force_opposite(m)) << "seed " << seed;
    EXPECT_EQ(adj.num_nonmanifold_facets, 0u);
    for (FacetId f = 0; f < adj.opposite.size(); ++f)
      if (adj[f] != kBorder) {
        EXPECT_EQ(adj[adj[f]], f);
      }
  }
}

TEST(TetAdjacency, DuplicatedTetMakesNonManifoldFacets) {
  TetMesh m = datasets::make_structured_grid(3, 3, 3);
  // Tet 100 lies inside the grid: its interior facets become 3-way, its border ones 2-way.
  const TetAdjacency before = build_tet_adjacency(m);
  std::size_t interior = 0;
  for (unsigned lf = 0; lf < 4; ++lf) interior += before[facet_of(100, lf)] != kBorder;
  m.tets.push_back(m.tets[100]);
  const TetAdjacency adj = build_tet_adjacency(m);
  EXPECT_EQ(adj.num_nonmanifold_facets, 3 * interior);
  EXPECT_EQ(adj.opposite, brute_force_opposite(m));
}

TEST(TetAdjacency, TwoTetsOnTheSameSideOfAFacetAreNotNeighbours) {
  // (0,1,2,3) and (0,1,2,4) are both positive with 3 and 4 above the triangle 012: a fold-over.
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.3, 0.1, 2}};
  m.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}};
  ASSERT_EQ(classify_tets(m).positive, 2u);
  const TetAdjacency adj = build_tet_adjacency(m);
  EXPECT_EQ(adj.num_nonmanifold_facets, 2u);
  EXPECT_EQ(adj[facet_of(0, 3)], kNonManifold);
  EXPECT_EQ(adj[facet_of(1, 3)], kNonManifold);
  // A tet listed twice is not a closed mesh of its own either.
  TetMesh d;
  d.points = m.points;
  d.tets = {{0, 1, 2, 3}, {0, 1, 2, 3}};
  EXPECT_EQ(build_tet_adjacency(d).num_nonmanifold_facets, 8u);
  // Properly glued: the apex below the triangle.
  m.points[4] = {0.3, 0.1, -2};
  m.tets[1] = {0, 2, 1, 4};
  EXPECT_EQ(build_tet_adjacency(m)[facet_of(0, 3)], facet_of(1, 3));
}

TEST(TetAdjacency, GridBorderFacetCountIsExact) {
  const TetMesh m = datasets::make_structured_grid(5, 6, 7);
  const TetAdjacency adj = build_tet_adjacency(m);
  EXPECT_EQ(adj.num_border_facets, 4u * (5 * 6 + 6 * 7 + 5 * 7));
  EXPECT_EQ(adj.num_nonmanifold_facets, 0u);
}

TEST(TetAdjacency, IdenticalAtOneAndTwoThreads) {
  const TetMesh m = random_mesh(11, 0.8);
  TetAdjacency one, two;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    one = build_tet_adjacency(m);
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    two = build_tet_adjacency(m);
  }
  EXPECT_EQ(one.opposite, two.opposite);
}

TEST(TetAdjacency, VertexOutOfRangeIsAnInternalError) {
  // The buckets are per vertex: an index past the points must not be written through.
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}};
  EXPECT_THROW(build_tet_adjacency(m), InternalError);
}

TEST(TetAdjacency, IsolatedVerticesAndATetAlone) {
  TetMesh m;
  m.points = {{5, 5, 5}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {7, 7, 7}};
  m.tets = {{1, 2, 3, 4}};
  const TetAdjacency adj = build_tet_adjacency(m);
  EXPECT_EQ(adj.num_border_facets, 4u);
  for (FacetId f = 0; f < 4; ++f) EXPECT_TRUE(adj.is_border(f));
}

TEST(TetAdjacency, EmptyMesh) {
  const TetAdjacency adj = build_tet_adjacency(TetMesh{});
  EXPECT_TRUE(adj.opposite.empty());
  EXPECT_EQ(adj.num_border_facets, 0u);
}

}  // namespace
}  // namespace hexflow
