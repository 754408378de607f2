#include "hexflow/kernels/pointset/spatial_hash.h"

#include <oneapi/tbb/parallel_for.h>

#include <bit>
#include <cmath>
#include <limits>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr int kBits = 21;  // per axis: 63 bits
constexpr std::int64_t kMaxCell = (std::int64_t{1} << 20);

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  // Cells are offset by 1 so that the -1 neighbours of cell 0 stay non-negative.
  return (static_cast<std::uint64_t>(x + 1) << (2 * kBits)) | (static_cast<std::uint64_t>(y + 1) << kBits) |
         static_cast<std::uint64_t>(z + 1);
}
}  // namespace

Deduplication deduplicate_points(std::span<const Vec3> points, double tolerance) {
  const std::size_t n = points.size();
  HEXFLOW_ASSERT(n < kNone);
  Deduplication out;
  if (n == 0) return out;
  const BoundingBox box = bounding_box(points);
  const Vec3 extent = box.max - box.min;
  double cell = tolerance / std::sqrt(3.0);
  cell = std::max(cell, extent.maxCoeff() / static_cast<double>(kMaxCell - 2));
  if (!(cell > 0)) cell = 1;  // all points coincide
  auto cell_of = [&](const Vec3& p) {
    std::array<std::int64_t, 3> c;
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((p[d] - box.min[d]) / cell)), 0,
                                      kMaxCell - 1);
    return c;
  };
  auto key_of = [&](std::uint32_t i) {
    const auto c = cell_of(points[i]);
    return pack(c[0], c[1], c[2]);
  };
  CellMinHash hash(n, key_of);
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const auto c = cell_of(points[i]);
      hash.insert(pack(c[0], c[1], c[2]), static_cast<std::uint32_t>(i));
    }
  });
  // First step: the smallest cell minimum within the tolerance (the own cell's always counts).
  NoInitVector<std::uint32_t> step(n);  // every entry written below
  const double tol2 = tolerance * tolerance;
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const auto c = cell_of(points[i]);
      std::uint32_t best = hash.find(pack(c[0], c[1], c[2]));
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            if (dx == 0 && dy == 0 && dz == 0) continue;  // the own cell: best already
            const std::uint32_t m = hash.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
            if (m < best && (points[m] - points[i]).squaredNorm() <= tol2) best = m;
          }
      step[i] = best;
    }
  });
  out.representative.resize(n);
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      std::uint32_t x = step[i];
      while (step[x] != x) x = step[x];  // ids decrease along a chain: it ends
      out.representative[i] = x;
    }
  });
  // The kept ids in increasing order: counted per fixed block, then each block writes its own.
  constexpr std::size_t kBlock = 1 << 16;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::size_t> first(blocks + 1, 0);
  oneapi::tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    std::size_t c = 0;
    for (std::size_t i = b * kBlock, e = std::min(n, i + kBlock); i < e; ++i) c += step[i] == i;
    first[b + 1] = c;
  });
  for (std::size_t b = 0; b < blocks; ++b) first[b + 1] += first[b];
  out.kept.resize(first[blocks]);
  oneapi::tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    std::size_t k = first[b];
    for (std::size_t i = b * kBlock, e = std::min(n, i + kBlock); i < e; ++i)
      if (step[i] == i) out.kept[k++] = static_cast<std::uint32_t>(i);
  });
  return out;
}

}  // namespace hexflow::kernels
