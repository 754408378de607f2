#include "hexflow/engine/spatial_order.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <utility>

#include "hexflow/engine/parallel.h"

namespace hexflow {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr double kCells = double((1u << 21) - 1);

std::uint64_t spread_bits(std::uint64_t v) {  // bit b of v to bit 3b
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

MortonCoder::MortonCoder(const BoundingBox& box) {
  lo_ = box.empty() ? Vec3::Zero() : box.min;
  scale_ = box.extent().cwiseMax(Vec3::Constant(1e-300)).cwiseInverse() * kCells;
}

std::uint64_t MortonCoder::operator()(const Vec3& x) const {
  // Clamped, so that a point off the box (or NaN) still gets a key in range.
  auto cell = [&](int d) {
    const double f = (x[d] - lo_[d]) * scale_[d];
    return std::uint64_t(f >= 0 ? std::min(f, kCells) : 0.0);
  };
  return spread_bits(cell(0)) | spread_bits(cell(1)) << 1 | spread_bits(cell(2)) << 2;
}

namespace {

// Whether the keys never decrease: then (key, index) order is the identity, with no sort.
bool non_decreasing(std::span<const std::uint64_t> key) {
  if (key.size() < 2) return true;
  return oneapi::tbb::parallel_reduce(
      Range(1, key.size(), kGrainCheap), true,
      [&](const Range& r, bool ok) {
        for (std::size_t i = r.begin(); ok && i != r.end(); ++i) ok = key[i - 1] <= key[i];
        return ok;
      },
      [](bool a, bool b) { return a && b; });
}

std::vector<std::uint64_t> vertex_keys(const TetMesh& mesh, const MortonCoder& code) {
  std::vector<std::uint64_t> key(mesh.points.size());
  oneapi::tbb::parallel_for(Range(0, key.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) key[i] = code(mesh.points[i]);
  });
  return key;
}

std::vector<std::uint64_t> tet_keys(const TetMesh& mesh, const MortonCoder& code) {
  std::vector<std::uint64_t> key(mesh.tets.size());
  oneapi::tbb::parallel_for(Range(0, key.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const Tet& q = mesh.tets[t];
      key[t] = code((mesh.points[q[0]] + mesh.points[q[1]] + mesh.points[q[2]] + mesh.points[q[3]]) * 0.25);
    }
  });
  return key;
}

}  // namespace

std::vector<index_t> order_by_key(std::span<const std::uint64_t> key) {
  if (non_decreasing(key)) {
    std::vector<index_t> order(key.size());
    oneapi::tbb::parallel_for(Range(0, key.size(), kGrainCheap), [&](const Range& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) order[i] = static_cast<index_t>(i);
    });
    return order;
  }
  std::vector<std::pair<std::uint64_t, index_t>> pairs(key.size());
  oneapi::tbb::parallel_for(Range(0, key.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) pairs[i] = {key[i], static_cast<index_t>(i)};
  });
  oneapi::tbb::parallel_sort(pairs.begin(), pairs.end());  // pairs are unique: deterministic
  std::vector<index_t> order(key.size());
  oneapi::tbb::parallel_for(Range(0, key.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) order[i] = pairs[i].second;
  });
  return order;
}

std::vector<index_t> rank_by_key(std::span<const std::uint64_t> key) { return inverse_permutation(order_by_key(key)); }

std::vector<index_t> inverse_permutation(std::span<const index_t> order) {
  std::vector<index_t> rank(order.size());
  oneapi::tbb::parallel_for(Range(0, order.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) rank[order[i]] = static_cast<index_t>(i);
  });
  return rank;
}

bool is_morton_ordered(const TetMesh& mesh) {
  const MortonCoder code(bounding_box(mesh.points));
  return non_decreasing(vertex_keys(mesh, code)) && non_decreasing(tet_keys(mesh, code));
}

std::vector<index_t> morton_vertex_rank(const TetMesh& mesh) {
  const std::vector<std::uint64_t> key = vertex_keys(mesh, MortonCoder(bounding_box(mesh.points)));
  if (non_decreasing(key)) return {};
  return rank_by_key(key);
}

MortonRenumbering renumber_along_morton(const TetMesh& mesh) {
  MortonRenumbering m;
  const std::size_t nv = mesh.points.size(), nt = mesh.tets.size();
  const MortonCoder code(bounding_box(mesh.points));
  std::vector<std::uint64_t> key = vertex_keys(mesh, code);
  m.old_vertex = order_by_key(key);
  m.new_vertex = inverse_permutation(m.old_vertex);
  key = tet_keys(mesh, code);
  m.old_tet = order_by_key(key);
  m.new_tet = inverse_permutation(m.old_tet);
  std::vector<std::uint64_t>().swap(key);
  m.mesh.points.resize(nv);
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) m.mesh.points[i] = mesh.points[m.old_vertex[i]];
  });
  m.mesh.tets.resize(nt);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t)
      for (unsigned k = 0; k < 4; ++k) m.mesh.tets[t][k] = m.new_vertex[mesh.tets[m.old_tet[t]][k]];
  });
  return m;
}

}  // namespace hexflow
