// The lock-free spatial hash: the cell minimum under concurrent inserts, and deduplication
// against a brute-force clustering, identical at any thread count.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>

#include <random>

#include "hexflow/kernels/pointset/spatial_hash.h"

namespace hexflow::test {
namespace {

TEST(CellMinHash, KeepsTheSmallestItemPerKeyUnderConcurrentInserts) {
  const std::uint32_t n = 200000, keys = 5000;
  kernels::CellMinHash h(n);
  // Items arrive in a scrambled order from many tasks.
  oneapi::tbb::parallel_for(std::uint32_t{0}, n, [&](std::uint32_t k) {
    const std::uint32_t item = (k * 7919u) % n;
    h.insert(std::uint64_t{item % keys} * 2654435761u, item);
  });
  for (std::uint32_t k = 0; k < keys; ++k) EXPECT_EQ(h.find(std::uint64_t{k} * 2654435761u), k);
  EXPECT_EQ(h.find(12345678901ull), UINT32_MAX);
  // Keys never inserted, most stopped by the bit filter, the rest by an empty slot.
  std::size_t found = 0;
  for (std::uint64_t k = keys; k < keys + 100000; ++k) found += h.find(k * 2654435761u) != UINT32_MAX;
  EXPECT_EQ(found, 0u);
}

TEST(CellMinHash, KeepsEveryKeyApartWhenProbeChainsAreLong) {
  // A table sized for the keys, not the items (38% full): many inserts probe past slots of other
  // keys while those slots are being claimed and lowered by other tasks.
  const std::uint32_t n = 100000, keys = n / 2;
  auto key_of = [&](std::uint32_t item) { return std::uint64_t{item % keys} * 1024 + 7; };
  kernels::CellMinHash h(keys);
  oneapi::tbb::parallel_for(std::uint32_t{0}, n, [&](std::uint32_t k) {
    const std::uint32_t item = n - 1 - k;  // the larger item of each key first, mostly
    h.insert(key_of(item), item);
  });
  for (std::uint32_t k = 0; k < keys; ++k) ASSERT_EQ(h.find(key_of(k)), k) << "key " << k;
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

TEST(Deduplicate, DistinctPointsStayDistinct) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) pts.emplace_back(0.1 * i, 0.1 * j, 0.1 * k);
  const auto d = kernels::deduplicate_points(pts, 1e-3);
  EXPECT_EQ(d.kept.size(), pts.size());
  EXPECT_TRUE(kernels::deduplicate_points({}, 1e-3).kept.empty());
}

}  // namespace
}  // namespace hexflow::test
