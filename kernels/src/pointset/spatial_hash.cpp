#include "hexflow/kernels/pointset/spatial_hash.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

#include "cell_table.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/no_init_allocator.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
using detail::CellTable;
constexpr std::int64_t kMaxCell = std::int64_t{1} << 20;
// About this many points per block if they filled their box: a point's 27 cells then leave its
// block only within one cell of a face, a few percent of the points at the pipeline's tolerance.
constexpr double kPointsPerBlock = 8;

// The 26 neighbour offsets of a packed key (see detail::pack_cell).
std::array<std::uint64_t, 26> neighbour_offsets() {
  std::array<std::uint64_t, 26> off{};
  std::size_t k = 0;
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        if (dx != 0 || dy != 0 || dz != 0)
          off[k++] = static_cast<std::uint64_t>(dx * (std::int64_t{1} << (2 * detail::kCellBits)) +
                                                dy * (std::int64_t{1} << detail::kCellBits) + dz);
  return off;
}
}  // namespace

Deduplication deduplicate_points(std::span<const Vec3> points, double tolerance) {
  const std::size_t n = points.size();
  HEXFLOW_ASSERT(n < CellTable::kNone);
  Deduplication out;
  if (n == 0) return out;
  const BoundingBox box = bounding_box(points);
  const Vec3 extent = box.max - box.min;
  double cell = tolerance / std::sqrt(3.0);
  cell = std::max(cell, extent.maxCoeff() / static_cast<double>(kMaxCell - 2));
  if (!(cell > 0)) cell = 1;  // all points coincide
  auto coordinate = [&](double x, int d) {
    const double q = std::floor((x - box.min[d]) / cell);  // clamped before the cast: NaN goes to 0
    return q >= 0 ? static_cast<std::uint64_t>(std::min(q, static_cast<double>(kMaxCell - 1))) : std::uint64_t{0};
  };
  NoInitVector<std::uint64_t> keys(n);  // every entry written below
  std::atomic<bool> not_finite{false};
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    bool bad = false;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Vec3& p = points[i];
      bad |= !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));  // (a sum may overflow)
      keys[i] = detail::pack_cell(coordinate(p[0], 0), coordinate(p[1], 1), coordinate(p[2], 2));
    }
    if (bad) not_finite.store(true, std::memory_order_relaxed);
  });
  // A point that is not finite would land in a cell at random and merge with whatever is there.
  if (not_finite.load()) throw InternalError("deduplicate_points: a point is not finite", std::source_location::current());
  std::uint64_t cells_per_axis[3];
  for (int d = 0; d < 3; ++d) cells_per_axis[d] = coordinate(box.max[d], d) + 1;
  const CellTable table(keys, detail::block_shift_for(cells_per_axis, static_cast<double>(n) / kPointsPerBlock));
  keys = {};

  // First step: the smallest cell minimum within the tolerance (the own cell's always counts),
  // visited region by region so that the lookups stay in that region's table.
  NoInitVector<std::uint32_t> step(n);  // every entry written below
  const double tol2 = tolerance * tolerance;
  const std::array<std::uint64_t, 26> offsets = neighbour_offsets();
  const auto order = table.order();
  const auto sorted_keys = table.sorted_keys();
  oneapi::tbb::parallel_for(Range(0, table.regions(), 1), [&](const Range& rr) {
    for (std::size_t r = rr.begin(); r != rr.end(); ++r) {
      const CellTable::Region own = table.region(static_cast<std::uint32_t>(r));
      for (std::size_t j = table.region_begin(r); j != table.region_end(r); ++j) {
        const std::uint32_t i = order[j];
        const std::uint64_t key = sorted_keys[j];
        std::uint32_t best = own.find(key);
        const bool inside = table.neighbours_in_block(key);
        for (const std::uint64_t off : offsets) {
          const std::uint64_t k = key + off;
          const std::uint32_t m = inside ? own.find(k) : table.find(k);
          if (m < best && (points[m] - points[i]).squaredNorm() <= tol2) best = m;
        }
        step[i] = best;
      }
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
  for (std::size_t i = 0; i < n; ++i)
    if (step[i] == i) out.kept.push_back(static_cast<std::uint32_t>(i));
  return out;
}

}  // namespace hexflow::kernels
