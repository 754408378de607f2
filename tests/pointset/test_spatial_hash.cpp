// The spatial hash: the cell table by regions, and deduplication against a brute-force
// clustering and a reference with one ordered map of cells, identical at any thread count.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>

#include <array>
#include <limits>
#include <map>
#include <random>

#include "hexflow/engine/errors.h"
#include "hexflow/kernels/pointset/spatial_hash.h"
#include "pointset/cell_table.h"

namespace hexflow::test {
namespace {

std::uint64_t cell_key(std::uint32_t k) {  // spread over a 64^3 box of cells
  return kernels::detail::pack_cell(k % 64, k / 64 % 64, k / 4096 % 64);
}

TEST(CellTable, KeepsTheSmallestItemPerKey) {
  const std::uint32_t n = 200000, keys = 5000;
  // Items scrambled over the keys; 128 regions of blocks 4 cells a side.
  std::vector<std::uint64_t> key_of(n);
  for (std::uint32_t i = 0; i < n; ++i) key_of[i] = cell_key((i * 7919u) % n % keys * 37u);
  const kernels::detail::CellTable t(key_of, 2);
  ASSERT_EQ(t.regions(), 128u);
  std::vector<std::uint32_t> smallest(n, UINT32_MAX);
  for (std::uint32_t i = n; i-- > 0;) smallest[(i * 7919u) % n % keys] = i;
  for (std::uint32_t k = 0; k < keys; ++k) EXPECT_EQ(t.find(cell_key(k * 37u)), smallest[k]) << "key " << k;
  // Keys never inserted: most stopped by a region's bit filter, the rest by an empty slot.
  std::size_t found = 0;
  for (std::uint32_t k = 0; k < 64 * 64 * 64; ++k) found += k % 37 != 0 && t.find(cell_key(k)) != UINT32_MAX;
  EXPECT_EQ(found, 0u);
}

TEST(CellTable, SortsItemsByRegionInIncreasingOrder) {
  std::mt19937_64 rng(7);
  const std::uint32_t n = 30000;
  std::vector<std::uint64_t> keys(n);
  for (auto& k : keys) k = cell_key(static_cast<std::uint32_t>(rng() % 20000));
  const kernels::detail::CellTable t(keys, 3);
  std::vector<bool> seen(n, false);
  for (std::size_t r = 0; r < t.regions(); ++r)
    for (std::size_t j = t.region_begin(r); j != t.region_end(r); ++j) {
      const std::uint32_t i = t.order()[j];
      ASSERT_FALSE(seen[i]);
      seen[i] = true;
      EXPECT_EQ(t.sorted_keys()[j], keys[i]);
      EXPECT_EQ(t.region_of(keys[i]), r);
      if (j > t.region_begin(r)) {
        EXPECT_LT(t.order()[j - 1], i);
      }
    }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), true), n);
}

TEST(CellTable, CellsInsideABlockHaveTheirNeighboursInItsRegion) {
  const std::vector<std::uint64_t> keys(40000, cell_key(0));  // 32 regions
  for (int shift : {0, 1, 2, 3, 5}) {
    const kernels::detail::CellTable t(keys, shift);
    std::size_t inside = 0;
    for (std::uint32_t x = 0; x < 40; ++x)
      for (std::uint32_t y = 0; y < 40; ++y)
        for (std::uint32_t z = 0; z < 40; ++z) {
          const std::uint64_t key = kernels::detail::pack_cell(x, y, z);
          if (!t.neighbours_in_block(key)) continue;
          ++inside;
          // The neighbours' keys as the deduplication forms them (cell -1 is field 0).
          for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
              for (std::int64_t dz = -1; dz <= 1; ++dz)
                ASSERT_EQ(t.region_of(key + static_cast<std::uint64_t>((dx << 42) + (dy << 21) + dz)), t.region_of(key))
                    << shift << ": " << x << " " << y << " " << z;
        }
    // Blocks of 2^shift cells: the inner (2^shift - 2)^3 cells of each, none below a shift of 2.
    const std::size_t block = std::size_t{1} << shift, side = block >= 2 ? block - 2 : 0;
    if (40 % block == 0) {
      EXPECT_EQ(inside, (40 / block * side) * (40 / block * side) * (40 / block * side)) << shift;
    }
  }
}

TEST(CellTable, BlockShiftLeavesEnoughBlocks) {
  const std::uint64_t cube[3] = {1 << 20, 1 << 20, 1 << 20}, flat[3] = {1 << 20, 1 << 20, 1};
  EXPECT_EQ(kernels::detail::block_shift_for(cube, 1), 20);
  EXPECT_EQ(kernels::detail::block_shift_for(cube, 64), 18);      // 4^3 blocks
  EXPECT_EQ(kernels::detail::block_shift_for(cube, 65), 17);      // 8^3
  EXPECT_EQ(kernels::detail::block_shift_for(flat, 1 << 20), 10);  // 1024^2 x 1
  const std::uint64_t few[3] = {3, 2, 1};
  EXPECT_EQ(kernels::detail::block_shift_for(few, 7), 0);  // fewer cells than blocks wanted
}

// Clusters of radius << tolerance, separated by >> tolerance.
std::vector<Vec3> clustered(std::size_t clusters, std::vector<std::uint32_t>& cluster_of) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> centers;
  for (std::size_t c = 0; c < clusters; ++c)  // on a jittered lattice of spacing 1
    centers.emplace_back(double(c % 17) + 0.2 * u(rng), double(c / 17 % 17) + 0.2 * u(rng), double(c / 289) + 0.2 * u(rng));
  std::vector<Vec3> pts;
  for (int rep = 0; rep < 4; ++rep)
    for (std::size_t c = 0; c < clusters; ++c) {
      if ((c + static_cast<std::size_t>(rep)) % 3 == 0) continue;  // clusters of 2..4 points
      pts.push_back(centers[c] + 1e-4 * Vec3(u(rng), u(rng), u(rng)));
      cluster_of.push_back(static_cast<std::uint32_t>(c));
    }
  return pts;
}

TEST(Deduplicate, MergesEachClusterIntoItsFirstPoint) {
  std::vector<std::uint32_t> cluster;
  const std::vector<Vec3> pts = clustered(2000, cluster);
  const auto d = kernels::deduplicate_points(pts, 1e-2);
  // Brute force: the first point of each cluster.
  std::vector<std::uint32_t> first(2000, UINT32_MAX);
  for (std::uint32_t i = 0; i < pts.size(); ++i) first[cluster[i]] = std::min(first[cluster[i]], i);
  std::vector<std::uint32_t> kept;
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(d.representative[i], first[cluster[i]]);
    if (first[cluster[i]] == i) kept.push_back(i);
  }
  EXPECT_EQ(d.kept, kept);
}

TEST(Deduplicate, IdenticalAtOneAndTwoThreads) {
  std::vector<std::uint32_t> cluster;
  std::vector<Vec3> pts = clustered(3000, cluster);
  // Add chains: points 0.6 tolerance apart in a row.
  for (int k = 0; k < 50; ++k) pts.push_back(Vec3(20 + 0.006 * k, 0, 0));
  kernels::Deduplication one, two;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    one = kernels::deduplicate_points(pts, 1e-2);
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    two = kernels::deduplicate_points(pts, 1e-2);
  }
  EXPECT_EQ(one.representative, two.representative);
  EXPECT_EQ(one.kept, two.kept);
  // Every merged point is within a chain of tolerance steps of a kept one, and kept points
  // are never within tolerance / sqrt(3) of each other.
  for (std::size_t a = 0; a + 1 < one.kept.size(); ++a)
    EXPECT_GT((pts[one.kept[a]] - pts[one.kept[a + 1]]).norm(), 1e-2 / std::sqrt(3.0) - 1e-12);
}

TEST(Deduplicate, MatchesAnOrderedMapOfCellsAcrossBlockFaces) {
  // Dense random points: most have a neighbour within the tolerance, chains are long, and the
  // blocks are 4 cells a side, so most points look up cells of other regions.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> pts(60000);
  for (auto& p : pts) p = Vec3(u(rng), u(rng), u(rng));
  const double tol = 0.02;
  // Reference: the same rule (the own cell's minimum, or a smaller neighbouring-cell minimum
  // within the tolerance, then chains) on a std::map of cells.
  const BoundingBox box = bounding_box(pts);
  const double cell = tol / std::sqrt(3.0);
  auto cell_of = [&](const Vec3& p) {
    std::array<std::int64_t, 3> c;
    for (int d = 0; d < 3; ++d) c[d] = static_cast<std::int64_t>(std::floor((p[d] - box.min[d]) / cell));
    return c;
  };
  std::map<std::array<std::int64_t, 3>, std::uint32_t> first;
  for (std::uint32_t i = 0; i < pts.size(); ++i) first.emplace(cell_of(pts[i]), i);
  std::vector<std::uint32_t> step(pts.size());
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    const auto c = cell_of(pts[i]);
    std::uint32_t best = first.at(c);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = first.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it != first.end() && it->second < best && (pts[it->second] - pts[i]).squaredNorm() <= tol * tol)
            best = it->second;
        }
    step[i] = best;
  }
  std::vector<std::uint32_t> kept;
  std::size_t longest = 0;
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    std::size_t length = 0;
    while (step[step[i]] != step[i]) step[i] = step[step[i]], ++length;  // smaller ids are final already
    longest = std::max(longest, length);
    if (step[i] == i) kept.push_back(i);
  }
  ASSERT_GT(longest, 0u);
  ASSERT_LT(kept.size(), pts.size() * 3 / 4);
  for (int threads : {1, 2}) {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, threads);
    const auto d = kernels::deduplicate_points(pts, tol);
    EXPECT_EQ(d.representative, step) << threads << " threads";
    EXPECT_EQ(d.kept, kept) << threads << " threads";
  }
}

TEST(Deduplicate, DistinctPointsStayDistinct) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) pts.emplace_back(0.1 * i, 0.1 * j, 0.1 * k);
  const auto d = kernels::deduplicate_points(pts, 1e-3);
  EXPECT_EQ(d.kept.size(), pts.size());
  EXPECT_TRUE(kernels::deduplicate_points({}, 1e-3).kept.empty());
}

TEST(Deduplicate, RefusesAPointThatIsNotFinite) {
  std::vector<Vec3> pts(5000, Vec3(1, 2, 3));
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] += Vec3(0.1 * double(i % 17), 0.1 * double(i % 13), 0);
  pts[4321].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(kernels::deduplicate_points(pts, 1e-3), InternalError);
  pts[4321].y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(kernels::deduplicate_points(pts, 1e-3), InternalError);
  // Finite, though the sum of the coordinates is not.
  const std::vector<Vec3> huge = {Vec3(1e308, 1e308, 0), Vec3(0, 0, 0), Vec3(0, 0, 0)};
  const auto d = kernels::deduplicate_points(huge, 1e-3);
  EXPECT_EQ(d.kept, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(d.representative, (std::vector<std::uint32_t>{0, 1, 1}));
}

}  // namespace
}  // namespace hexflow::test
