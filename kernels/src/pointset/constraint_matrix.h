/// The curl correction's constraint matrix W^1/2 A (closure rows of the FF-regular triangles,
/// boundary rows), matrix-free: products for CGLS, Kaczmarz sweeps for CGMN. Private to
/// curl_correction.cpp (a header only to keep that file small).
#pragma once
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <span>
#include <vector>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/kernels/pointset/edge_transport.h"
#include "hexflow/kernels/pointset/mesh_triangles.h"

namespace hexflow::kernels::curl_detail {

using Range = oneapi::tbb::blocked_range<std::size_t>;

// One boundary row: (g_e + c_e)[axis] = 0.
struct BoundaryRow {
  EdgeId edge;
  std::uint8_t axis;
};

// A cube rotation as a signed permutation: (R v)[d] = sign[d] v[perm[d]].
struct SignedPermutation {
  std::array<std::uint8_t, 3> perm;
  std::array<double, 3> sign;
};

inline SignedPermutation signed_permutation(CubeRotation r) {
  SignedPermutation t{};
  for (int d = 0; d < 3; ++d) t.perm[d] = r.perm()[d], t.sign[d] = r.sign()[d];
  return t;
}

// The solver works on W^1/2 A with W = 1/3 on closure rows (three unit entries) and 1 on
// boundary rows (one): every row of unit norm. That changes neither the solutions of A c = b
// nor the minimum-norm one, only the norm CGLS minimises the residual in (and stops in).
inline const double kClosureScale = 1 / std::sqrt(3.0);

// The entries of (W^1/2 A)^T per incidence, as signed "permutations" of the row's three
// values, so that the transpose product has no branch: 0..23 R^T (role jk), then +I (role ij),
// -I (role ik), all scaled by kClosureScale, and e_d y[0] for a boundary row constraining axis d.
constexpr std::uint8_t kPlus = CubeRotation::kCount, kMinus = kPlus + 1, kBoundary = kMinus + 1;

inline const std::array<SignedPermutation, kBoundary + 3>& transpose_ops() {
  static const auto table = [] {
    std::array<SignedPermutation, kBoundary + 3> t{};
    for (int i = 0; i < CubeRotation::kCount; ++i) t[i] = signed_permutation(CubeRotation::from_index(i).inverse());
    t[kPlus] = {{0, 1, 2}, {1, 1, 1}};
    t[kMinus] = {{0, 1, 2}, {-1, -1, -1}};
    for (int i = 0; i <= kMinus; ++i)
      for (double& v : t[i].sign) v *= kClosureScale;
    for (int d = 0; d < 3; ++d) {
      t[kBoundary + d] = {{0, 0, 0}, {0, 0, 0}};
      t[kBoundary + d].sign[d] = 1;
    }
    return t;
  }();
  return table;
}

// The rotations with their signs in T (the homogeneous sweeps compute in T, the rest in double).
template <class T>
struct SignedPermutationOf {
  std::array<std::uint8_t, 3> perm;
  std::array<T, 3> sign;
};

template <class T>
const std::array<SignedPermutationOf<T>, CubeRotation::kCount>& rotation_signs() {
  static const auto table = [] {
    std::array<SignedPermutationOf<T>, CubeRotation::kCount> t{};
    for (int i = 0; i < CubeRotation::kCount; ++i) {
      const CubeRotation r = CubeRotation::from_index(i);
      for (int d = 0; d < 3; ++d) t[i].perm[d] = r.perm()[d], t[i].sign[d] = static_cast<T>(r.sign()[d]);
    }
    return t;
  }();
  return table;
}

// The constraint matrix A, matrix-free, in its own numbering: columns (3 per edge) in Morton
// order of the edge midpoints, closure rows (3 per FF-regular triangle) in the order a sweep of
// the columns first meets them, then one row per boundary row. Each product is a gather of neighbour values; in the
// mesh's numbering those reads miss the cache almost every time (measured: 2/3 of the solve's
// cycles waited on two loads), along a space-filling curve they mostly hit.
class ConstraintMatrix {
 public:
  ConstraintMatrix(std::span<const Vec3> points, const MeshEdges& edges, const MeshTriangles& tris,
                   const std::vector<TriId>& regular, const std::vector<BoundaryRow>& boundary,
                   const EdgeTransport& transport)
      : num_edges_(edges.edges.size()), num_tris_(regular.size()) {
    const MortonCoder code(bounding_box(points));
    number_columns(code, points, edges);
    number_rows(tris, regular, transport);
    boundary_.resize(boundary.size());
    for (std::size_t b = 0; b < boundary.size(); ++b)
      boundary_[b] = {static_cast<EdgeId>(col_of_edge_[boundary[b].edge]), boundary[b].axis};
    // In column order: the sweeps and sums over them then read x in order (in the mesh's edge
    // order they missed the cache: an eighth of a sweep's time for a twentieth of its rows).
    std::sort(boundary_.begin(), boundary_.end(), [](const BoundaryRow& l, const BoundaryRow& r) {
      return l.edge != r.edge ? l.edge < r.edge : l.axis < r.axis;
    });
  }

  std::size_t rows() const { return 3 * num_tris_ + boundary_.size(); }
  std::size_t cols() const { return 3 * num_edges_; }
  std::size_t closure_rows() const { return 3 * num_tris_; }
  std::size_t boundary_rows() const { return boundary_.size(); }
  // Column block of mesh edge e.
  std::size_t column(EdgeId e) const { return col_of_edge_[e]; }

  // y = A x with the closure rows scaled by closure_scale (in double, stored as T); returns
  // y . y, summed per fixed block of rows in block order (bitwise identical at any thread
  // count): CGLS's |A p|^2 without a pass more.
  template <class T>
  double apply_norm(std::span<const T> x, std::span<T> y, double closure_scale) const {
    return rows_pass<T>(x, y.data(), nullptr, closure_scale);
  }

  // |b - W^1/2 A x|^2 without storing A x, summed as apply_norm.
  double residual_norm2(std::span<const double> x, std::span<const double> b) const {
    return rows_pass<double>(x, nullptr, b.data(), kClosureScale);
  }

  // out = (W^1/2 A)^T y for the column blocks [first, last): a gather per block over its
  // incidences (build_incidence first), in a fixed order (deterministic), summed in double.
  template <class T>
  void apply_scaled_transpose(std::size_t first, std::size_t last, std::span<const T> y, double* out) const {
    HEXFLOW_ASSERT(ptr_.size() == num_edges_ + 1);
    const auto& ops = transpose_ops();
    for (std::size_t e = first; e != last; ++e) {
      double acc[3] = {0, 0, 0};
      for (std::size_t k = ptr_[e]; k != ptr_[e + 1]; ++k) {
        const T* yt = &y[row_[k]];
        const SignedPermutation& t = ops[op_[k]];
        for (int d = 0; d < 3; ++d) acc[d] += t.sign[d] * double{yt[t.perm[d]]};
      }
      for (int d = 0; d < 3; ++d) out[3 * (e - first) + d] = acc[d];
    }
  }

  // Colours blocks of consecutive triangles (in the row order: compact regions) so that no two
  // blocks of a colour share a column: greedy in block order, one bit per colour and column.
  // Returns false if that takes more than max_colours (at most 64; then there is no sweep). The
  // blocks are as large as leaves ~256 of them, within 512 to 8192 triangles: a block's entries
  // are cold when its colour comes (the neighbouring blocks ran in other colours), so larger
  // blocks reload fewer (512 -> 8192 triangles: ~10% faster on 2.2 M); the size depends on the
  // mesh only.
  bool colour_blocks(int max_colours = 64) {
    HEXFLOW_ASSERT(max_colours >= 1 && max_colours <= 64);
    const std::uint64_t all = max_colours == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << max_colours) - 1;
    sweep_block_ = std::clamp<std::size_t>(std::bit_floor(std::max<std::size_t>(num_tris_ / 256, 1)), 512, 8192);
    const std::size_t nblk = (num_tris_ + sweep_block_ - 1) / sweep_block_;
    std::vector<std::uint64_t> used(num_edges_, 0);
    std::vector<std::uint8_t> colour(nblk);
    std::size_t ncol = 0;
    for (std::size_t blk = 0; blk < nblk; ++blk) {
      const std::size_t first = blk * sweep_block_, last = std::min(num_tris_, first + sweep_block_);
      std::uint64_t forbid = 0;
      for (std::size_t k = first; k != last; ++k)
        for (int role = 0; role < 3; ++role) forbid |= used[tri_cols_[k][role]];
      if ((forbid & all) == all) {
        colour_ptr_.clear();
        return false;
      }
      const int c = std::countr_zero(~forbid);
      for (std::size_t k = first; k != last; ++k)
        for (int role = 0; role < 3; ++role) used[tri_cols_[k][role]] |= std::uint64_t{1} << c;
      colour[blk] = static_cast<std::uint8_t>(c);
      ncol = std::max(ncol, static_cast<std::size_t>(c) + 1);
    }
    colour_ptr_.assign(ncol + 1, 0);
    for (std::uint8_t c : colour) ++colour_ptr_[c + 1u];
    for (std::size_t c = 0; c < ncol; ++c) colour_ptr_[c + 1] += colour_ptr_[c];
    colour_blocks_.resize(nblk);
    std::vector<std::size_t> fill(colour_ptr_.begin(), colour_ptr_.end() - 1);
    for (std::size_t blk = 0; blk < nblk; ++blk) colour_blocks_[fill[colour[blk]]++] = static_cast<index_t>(blk);
    return true;
  }
  std::size_t colours() const { return colour_ptr_.empty() ? 0 : colour_ptr_.size() - 1; }
  // Makes apply_scaled_transpose usable (CGLS).
  void prepare_transpose() { build_incidence(); }

  // One relaxed Kaczmarz sweep over the rows of W^1/2 A x = b (b empty: 0). Forward: the
  // colours in order, in each block its triangles in order, then the boundary rows; backward
  // exactly the reverse. Blocks of a colour share no column, so they run in parallel and the
  // result is that of the sequential sweep at any thread count. A triangle's three rows touch
  // disjoint entries (and have unit norm): they are projected together.
  template <class T>
  void sweep(std::span<T> x, std::span<const double> b, double omega, bool forward) const {
    HEXFLOW_ASSERT(!colour_ptr_.empty() || num_tris_ == 0);
    const auto& rot = rotation_signs<double>();
    const double s = kClosureScale;
    const double* rhs = b.empty() ? nullptr : b.data();
    auto triangle = [&](std::size_t k) {
      T* x0 = &x[3 * std::size_t{tri_cols_[k][0]}];
      T* x1 = &x[3 * std::size_t{tri_cols_[k][1]}];
      T* x2 = &x[3 * std::size_t{tri_cols_[k][2]}];
      const auto& r = rot[tri_rot_[k]];
      for (int d = 0; d < 3; ++d) {
        const double v0 = x0[d], v1 = x1[r.perm[d]], v2 = x2[d];
        const double delta = omega * s * ((rhs ? rhs[3 * k + d] : 0.0) - s * (v0 + r.sign[d] * v1 - v2));
        x0[d] = static_cast<T>(v0 + delta);
        x1[r.perm[d]] = static_cast<T>(v1 + r.sign[d] * delta);
        x2[d] = static_cast<T>(v2 - delta);
      }
    };
    // b = 0 (every sweep of CG's directions but the first) in T's own arithmetic: a triangle
    // waits on the stores of the one before it that shares an edge, and float -> double -> float
    // conversions on that chain nearly doubled its latency.
    const auto& rot_t = rotation_signs<T>();
    const T scale0 = static_cast<T>(-omega * s * s);
    auto homogeneous = [&](std::size_t k) {
      T* x0 = &x[3 * std::size_t{tri_cols_[k][0]}];
      T* x1 = &x[3 * std::size_t{tri_cols_[k][1]}];
      T* x2 = &x[3 * std::size_t{tri_cols_[k][2]}];
      const auto& r = rot_t[tri_rot_[k]];
      for (int d = 0; d < 3; ++d) {
        const T v0 = x0[d], v1 = x1[r.perm[d]], v2 = x2[d];
        const T delta = scale0 * ((v0 - v2) + r.sign[d] * v1);  // two operations deep, not three
        x0[d] = v0 + delta;
        x1[r.perm[d]] = v1 + r.sign[d] * delta;
        x2[d] = v2 - delta;
      }
    };
    auto blocks = [&](std::size_t c, auto&& one) {
      oneapi::tbb::parallel_for(Range(colour_ptr_[c], colour_ptr_[c + 1], 1), [&](const Range& rb) {
        for (std::size_t i = rb.begin(); i != rb.end(); ++i) {
          const std::size_t first = colour_blocks_[i] * sweep_block_;
          const std::size_t last = std::min(num_tris_, first + sweep_block_);
          if (forward)
            for (std::size_t k = first; k != last; ++k) one(k);
          else
            for (std::size_t k = last; k-- != first;) one(k);
        }
      });
    };
    auto colour = [&](std::size_t c) {
      if (rhs)
        blocks(c, triangle);
      else
        blocks(c, homogeneous);
    };
    auto boundary = [&] {  // one entry each, no two on the same entry: any order
      const std::size_t base = closure_rows();
      oneapi::tbb::parallel_for(Range(0, boundary_.size(), kGrainCheap), [&](const Range& rb) {
        for (std::size_t i = rb.begin(); i != rb.end(); ++i) {
          T& v = x[3 * std::size_t{boundary_[i].edge} + boundary_[i].axis];
          v = static_cast<T>(v + omega * ((rhs ? rhs[base + i] : 0.0) - v));
        }
      });
    };
    if (forward) {
      for (std::size_t c = 0; c < colours(); ++c) colour(c);
      boundary();
    } else {
      boundary();
      for (std::size_t c = colours(); c-- > 0;) colour(c);
    }
  }

 private:
  // Sum over the rows of (b - y)^2 (b null: y^2) for y = A x (closure rows scaled), storing y
  // where y is not null; partial sums per fixed block of rows, added in block order.
  template <class T>
  double rows_pass(std::span<const T> x, T* y, const double* b, double closure_scale) const {
    const auto& rot = rotation_signs<double>();
    const std::size_t nblk = (num_tris_ + kTriBlock - 1) / kTriBlock;
    partial_.resize(nblk + 1);
    oneapi::tbb::parallel_for(Range(0, nblk, 1), [&](const Range& rb) {
      for (std::size_t blk = rb.begin(); blk != rb.end(); ++blk) {
        double acc = 0;
        const std::size_t last = std::min(num_tris_, (blk + 1) * kTriBlock);
        for (std::size_t k = blk * kTriBlock; k != last; ++k) {
          const T* x0 = &x[3 * std::size_t{tri_cols_[k][0]}];
          const T* x1 = &x[3 * std::size_t{tri_cols_[k][1]}];
          const T* x2 = &x[3 * std::size_t{tri_cols_[k][2]}];
          const auto& r = rot[tri_rot_[k]];
          for (int d = 0; d < 3; ++d) {
            const double v = closure_scale * (double{x0[d]} + r.sign[d] * double{x1[r.perm[d]]} - double{x2[d]});
            if (y) y[3 * k + d] = static_cast<T>(v);
            const double e = b ? b[3 * k + d] - v : v;
            acc += e * e;
          }
        }
        partial_[blk] = acc;
      }
    });
    const std::size_t base = closure_rows();
    double acc = 0;  // the boundary rows: few, summed in one sequential pass
    for (std::size_t i = 0; i < boundary_.size(); ++i) {
      const double v = double{x[3 * std::size_t{boundary_[i].edge} + boundary_[i].axis]};
      if (y) y[base + i] = static_cast<T>(v);
      const double e = b ? b[base + i] - v : v;
      acc += e * e;
    }
    partial_[nblk] = acc;
    double sum = 0;
    for (double v : partial_) sum += v;
    return sum;
  }

  void number_columns(const MortonCoder& code, std::span<const Vec3> points, const MeshEdges& edges) {
    std::vector<std::uint64_t> key(num_edges_);
    oneapi::tbb::parallel_for(Range(0, num_edges_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t e = rr.begin(); e != rr.end(); ++e)
        key[e] = code(0.5 * (points[edges.edges[e][0]] + points[edges.edges[e][1]]));
    });
    col_of_edge_ = rank_by_key(key);
  }

  // Triangles in the order the column sweep of A^T first reaches them (columns in Morton
  // order): its gathers then read rows numbered just before, and A's gathers per triangle read
  // columns near the one that numbered it. (Morton order of the centroids left the A^T gather
  // waiting on memory half of its time: a triangle's three edges reach it far apart.)
  void number_rows(const MeshTriangles& tris, const std::vector<TriId>& regular, const EdgeTransport& transport) {
    // A triangle is first reached at its smallest column: the order is that of (smallest
    // column, k), one key per triangle (sorting the 3 (column, k) incidences and keeping each
    // triangle's first gave the same order at three times the sort).
    std::vector<std::uint64_t> first(num_tris_);
    oneapi::tbb::parallel_for(Range(0, num_tris_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) {
        const auto& e = tris.edges[regular[k]];
        const index_t c = std::min({col_of_edge_[e[0]], col_of_edge_[e[1]], col_of_edge_[e[2]]});
        first[k] = (std::uint64_t{c} << 32) | k;
      }
    });
    oneapi::tbb::parallel_sort(first.begin(), first.end());  // unique keys: deterministic
    std::vector<index_t> order(num_tris_);
    oneapi::tbb::parallel_for(Range(0, num_tris_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) order[k] = static_cast<index_t>(first[k] & 0xffffffffu);
    });
    tri_cols_.resize(num_tris_);
    tri_rot_.resize(num_tris_);
    oneapi::tbb::parallel_for(Range(0, num_tris_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) {
        const auto& e = tris.edges[regular[order[k]]];
        for (int role = 0; role < 3; ++role) tri_cols_[k][role] = col_of_edge_[e[role]];
        tri_rot_[k] = transport.rotation[e[0]].id;
      }
    });
  }

  // Incidences (column, entry) sorted by column then entry; entry = 3 k + role for closure rows
  // (role 0: ij, 1: jk, 2: ik) and closure_rows() + b for boundary row b. Only the products by
  // A^T need them (CGLS), not the sweeps (a sort of 7 M pairs at 1 M tets saved).
  void build_incidence() {
    const std::size_t nc = closure_rows();
    std::vector<std::uint64_t> pairs(nc + boundary_.size());
    oneapi::tbb::parallel_for(Range(0, num_tris_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k)
        for (std::size_t role = 0; role < 3; ++role)
          pairs[3 * k + role] = (std::uint64_t{tri_cols_[k][role]} << 32) | (3 * k + role);
    });
    oneapi::tbb::parallel_for(Range(0, boundary_.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t b = rr.begin(); b != rr.end(); ++b)
        pairs[nc + b] = (std::uint64_t{boundary_[b].edge} << 32) | (nc + b);
    });
    oneapi::tbb::parallel_sort(pairs.begin(), pairs.end());  // keys are unique: deterministic
    row_.resize(pairs.size());
    op_.resize(pairs.size());
    oneapi::tbb::parallel_for(Range(0, pairs.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) {
        const std::size_t entry = pairs[k] & 0xffffffffu;
        if (entry >= nc) {
          row_[k] = static_cast<std::uint32_t>(entry);
          op_[k] = static_cast<std::uint8_t>(kBoundary + boundary_[entry - nc].axis);
          continue;
        }
        row_[k] = static_cast<std::uint32_t>(entry - entry % 3);  // the triangle's first row
        switch (entry % 3) {
          case 0: op_[k] = kPlus; break;
          case 1: op_[k] = tri_rot_[entry / 3]; break;
          default: op_[k] = kMinus; break;
        }
      }
    });
    ptr_.assign(num_edges_ + 1, 0);
    oneapi::tbb::parallel_for(Range(0, num_edges_ + 1, kGrainCheap), [&](const Range& rr) {
      for (std::size_t e = rr.begin(); e != rr.end(); ++e)
        ptr_[e] = static_cast<std::size_t>(
            std::lower_bound(pairs.begin(), pairs.end(), std::uint64_t{e} << 32) - pairs.begin());
    });
  }

  std::size_t num_edges_, num_tris_;
  std::vector<std::size_t> colour_ptr_;  // colour c's blocks: colour_blocks_[colour_ptr_[c] ..]
  std::vector<index_t> colour_blocks_;
  std::vector<index_t> col_of_edge_;
  std::vector<std::array<index_t, 3>> tri_cols_;  // column blocks of roles ij, jk, ik
  std::vector<std::uint8_t> tri_rot_;             // R_ij of role ij's edge
  std::vector<BoundaryRow> boundary_;             // edge = column block
  std::vector<std::size_t> ptr_;
  std::vector<std::uint32_t> row_;  // first row of the incidence
  std::vector<std::uint8_t> op_;    // index into transpose_ops()
  static constexpr std::size_t kTriBlock = 1024;   // triangles per partial sum of rows_pass
  std::size_t sweep_block_ = 0;  // triangles per block of a sweep colour (colour_blocks)
  mutable std::vector<double> partial_;
};

}  // namespace hexflow::kernels::curl_detail
