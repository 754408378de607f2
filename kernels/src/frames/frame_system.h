/// detail: the linear system of the frame field (algorithms.md §1.3, §1.5) as an operator and a
/// block-Jacobi preconditioner of the shared parallel CG (kernels/sparse/pcg.h).
/// Included by frame_field.cpp only (a header so that kernels/CMakeLists.txt needs no change).
///
/// Unknowns are the stacked 9-vectors of the non-locked vertices. The matrix is
///   A = (L + mu I) (x) I9 + w^2 P,
/// L the unit-weight graph Laplacian (diagonal = full vertex degree, locked neighbours included:
/// their values go to the right-hand side), P projecting a normal vertex's coefficients
/// orthogonally to its two free directions u0, u8. L is applied from the neighbour lists alone
/// (every off-diagonal entry is -1): no values to read, half the memory traffic of a CSR SpMV.
/// The product sums x . y over fixed row blocks added in block order: bitwise identical at any
/// thread count.
#pragma once
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <span>
#include <vector>

#include "hexflow/kernels/frames/sh_l4.h"
#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels::detail {

struct FrameSystem {
  std::vector<std::size_t> ptr;      ///< nu + 1: neighbours of unknown u are nbr[ptr[u] ..)
  std::vector<index_t> nbr;          ///< unknown neighbours, increasing per row
  std::vector<double> degree;        ///< all neighbours, locked ones included
  std::vector<index_t> normal_slot;  ///< per unknown: index into u0 / u8, or kInvalid
  std::vector<SH9> u0, u8;           ///< per normal unknown: the free directions (unit, orthogonal)
  double w2 = 0;                     ///< boundary penalty
  std::size_t size() const { return degree.size(); }
};

namespace frame_cg {
constexpr std::size_t kRowBlock = 512;  // rows per reduction block: fixed, so sums are too
using BlockRange = oneapi::tbb::blocked_range<std::size_t>;

// Runs f(block, first_row, last_row) over the fixed row blocks, in parallel.
template <class F>
void for_blocks(std::size_t rows, F&& f) {
  const std::size_t blocks = (rows + kRowBlock - 1) / kRowBlock;
  oneapi::tbb::parallel_for(BlockRange(0, blocks, 1), [&](const BlockRange& br) {
    for (std::size_t b = br.begin(); b != br.end(); ++b) f(b, b * kRowBlock, std::min(rows, (b + 1) * kRowBlock));
  });
}

inline double sum_in_order(const std::vector<double>& v, std::size_t n) {
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += v[i];
  return s;
}

// z = M^-1 r for one row, M the 9x9 diagonal block of A: (d + mu) I on interior rows; at
// normal rows (d + mu) on span{u0, u8} and d + mu + w^2 orthogonally to it (closed form).
// The block (not only its diagonal) matters: the penalty is 10x the degree.
inline void precondition_row(const FrameSystem& s, double mu, std::size_t u, const double* r, double* z) {
  const double a = 1 / (s.degree[u] + mu);
  const index_t k = s.normal_slot[u];
  if (k == kInvalid) {
    for (int c = 0; c < 9; ++c) z[c] = a * r[c];
    return;
  }
  const double b = 1 / (s.degree[u] + mu + s.w2);
  const SH9& e0 = s.u0[k];
  const SH9& e8 = s.u8[k];
  double d0 = 0, d8 = 0;
  for (int c = 0; c < 9; ++c) d0 += e0[c] * r[c], d8 += e8[c] * r[c];
  d0 *= a - b, d8 *= a - b;
  for (int c = 0; c < 9; ++c) z[c] = b * r[c] + d0 * e0[c] + d8 * e8[c];
}

// y = A x for rows [first, last); returns sum over those rows of x . y.
inline double apply_rows(const FrameSystem& s, double mu, const double* x, double* y, std::size_t first,
                         std::size_t last) {
  double xy = 0;
  for (std::size_t u = first; u < last; ++u) {
    double acc[9] = {};
    for (std::size_t e = s.ptr[u]; e < s.ptr[u + 1]; ++e) {
      const double* in = x + std::size_t{s.nbr[e]} * 9;
      for (int c = 0; c < 9; ++c) acc[c] += in[c];
    }
    const double* xu = x + u * 9;
    double* yu = y + u * 9;
    const double d = s.degree[u] + mu;
    for (int c = 0; c < 9; ++c) yu[c] = d * xu[c] - acc[c];
    if (const index_t k = s.normal_slot[u]; k != kInvalid) {
      const SH9& e0 = s.u0[k];
      const SH9& e8 = s.u8[k];
      double d0 = 0, d8 = 0;
      for (int c = 0; c < 9; ++c) d0 += e0[c] * xu[c], d8 += e8[c] * xu[c];
      for (int c = 0; c < 9; ++c) yu[c] += s.w2 * (xu[c] - d0 * e0[c] - d8 * e8[c]);
    }
    for (int c = 0; c < 9; ++c) xy += xu[c] * yu[c];
  }
  return xy;
}
}  // namespace frame_cg

/// A + mu I (x) I9 as an operator of the shared CG: the product and p . q in one pass over
/// fixed row blocks, summed in block order.
class FrameOperator final : public LinearOperator {
 public:
  FrameOperator(const FrameSystem& s, double mu) : s_(s), mu_(mu), partial_((s.size() + frame_cg::kRowBlock - 1) / frame_cg::kRowBlock) {}
  std::size_t size() const override { return s_.size() * 9; }
  void apply(std::span<const double> x, std::span<double> y) const override { apply_dot(x, y); }
  double apply_dot(std::span<const double> x, std::span<double> y) const override {
    frame_cg::for_blocks(s_.size(), [&](std::size_t blk, std::size_t f, std::size_t l) {
      partial_[blk] = frame_cg::apply_rows(s_, mu_, x.data(), y.data(), f, l);
    });
    return frame_cg::sum_in_order(partial_, partial_.size());
  }

 private:
  const FrameSystem& s_;
  double mu_;
  mutable std::vector<double> partial_;
};

/// The 9x9 diagonal blocks of A + mu I, inverted in closed form (precondition_row).
class FrameBlockJacobi final : public Preconditioner {
 public:
  FrameBlockJacobi(const FrameSystem& s, double mu) : s_(s), mu_(mu) {}
  std::size_t block() const override { return 9; }
  void apply(std::size_t first, std::size_t last, const double* r, double* z) const override {
    for (std::size_t u = first / 9; u < last / 9; ++u) frame_cg::precondition_row(s_, mu_, u, r + u * 9, z + (u * 9 - first));
  }

 private:
  const FrameSystem& s_;
  double mu_;
};

}  // namespace hexflow::kernels::detail
