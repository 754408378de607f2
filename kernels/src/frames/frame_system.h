/// detail: the linear system of the frame field and its CG solver (algorithms.md §1.3, §1.5).
/// Included by frame_field.cpp only (a header so that kernels/CMakeLists.txt needs no change).
///
/// Unknowns are the stacked 9-vectors of the non-locked vertices. The matrix is
///   A = (L + mu I) (x) I9 + w^2 P,
/// L the unit-weight graph Laplacian (diagonal = full vertex degree, locked neighbours included:
/// their values go to the right-hand side), P projecting a normal vertex's coefficients
/// orthogonally to its two free directions u0, u8. L is applied from the neighbour lists alone
/// (every off-diagonal entry is -1): no values to read, half the memory traffic of a CSR SpMV.
/// CG runs three fused passes per iteration, with per-block partial sums over fixed row blocks
/// added in block order: bitwise identical at any thread count.
#pragma once
#include <oneapi/tbb/parallel_for.h>

#include <cmath>
#include <span>
#include <vector>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/progress.h"
#include "hexflow/kernels/frames/sh_l4.h"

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

struct FrameCgResult {
  int iterations = 0;
  double relative_residual = 0;
};

struct FrameCgWorkspace {
  std::vector<double> r, p, q, partial;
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

/// Solves (A + mu-shift) x = b from the initial x to |b - A x| <= tolerance |b|, with the
/// block-Jacobi preconditioner above.
inline FrameCgResult solve_frame_system(const FrameSystem& s, double mu, std::span<const double> b, std::span<double> x,
                                        double tolerance, int max_iterations, FrameCgWorkspace& w) {
  using namespace frame_cg;
  const std::size_t rows = s.size(), n = rows * 9, blocks = (rows + kRowBlock - 1) / kRowBlock;
  HEXFLOW_ASSERT(b.size() == n && x.size() == n);
  FrameCgResult res;
  for (auto* v : {&w.r, &w.p, &w.q}) v->resize(n);
  w.partial.assign(2 * blocks, 0.0);
  double* part = w.partial.data();
  double *r = w.r.data(), *p = w.p.data(), *q = w.q.data();

  // r = b - A x, p = z = M^-1 r; partial sums of b.b, r.z, r.r.
  for_blocks(rows, [&](std::size_t, std::size_t f, std::size_t l) { apply_rows(s, mu, x.data(), q, f, l); });
  std::vector<double> bb(blocks), rz0(blocks), rr0(blocks);
  for_blocks(rows, [&](std::size_t blk, std::size_t f, std::size_t l) {
    double sb = 0, sz = 0, sr = 0;
    for (std::size_t u = f; u < l; ++u) {
      for (std::size_t i = u * 9; i < u * 9 + 9; ++i) {
        r[i] = b[i] - q[i];
        sb += b[i] * b[i];
        sr += r[i] * r[i];
      }
      precondition_row(s, mu, u, r + u * 9, p + u * 9);
      for (std::size_t i = u * 9; i < u * 9 + 9; ++i) sz += r[i] * p[i];
    }
    bb[blk] = sb, rz0[blk] = sz, rr0[blk] = sr;
  });
  const double bnorm = std::sqrt(sum_in_order(bb, blocks));
  if (bnorm == 0) {
    for (double& v : x) v = 0;
    return res;
  }
  double rz = sum_in_order(rz0, blocks), rnorm = std::sqrt(sum_in_order(rr0, blocks));
  const double target = tolerance * bnorm;
  int it = 0;
  while (rnorm > target && it < max_iterations) {
    // Pass 1: q = A p and p.q.
    for_blocks(rows, [&](std::size_t blk, std::size_t f, std::size_t l) { part[blk] = apply_rows(s, mu, p, q, f, l); });
    const double pq = sum_in_order(w.partial, blocks);
    if (!(pq > 0)) break;  // not positive definite along p (or breakdown): stop, report
    const double alpha = rz / pq;
    // Pass 2: x += alpha p, r -= alpha q; r.z and r.r (z recomputed in pass 3, never stored).
    for_blocks(rows, [&](std::size_t blk, std::size_t f, std::size_t l) {
      double sz = 0, sr = 0;
      double z[9];
      for (std::size_t u = f; u < l; ++u) {
        for (std::size_t i = u * 9; i < u * 9 + 9; ++i) {
          x[i] += alpha * p[i];
          r[i] -= alpha * q[i];
          sr += r[i] * r[i];
        }
        precondition_row(s, mu, u, r + u * 9, z);
        for (int c = 0; c < 9; ++c) sz += r[u * 9 + c] * z[c];
      }
      part[blk] = sz, part[blocks + blk] = sr;
    });
    double rz_next = 0, rr = 0;
    for (std::size_t k = 0; k < blocks; ++k) rz_next += part[k], rr += part[blocks + k];
    const double beta = rz_next / rz;
    rz = rz_next;
    rnorm = std::sqrt(rr);
    // Pass 3: p = z + beta p.
    for_blocks(rows, [&](std::size_t, std::size_t f, std::size_t l) {
      double z[9];
      for (std::size_t u = f; u < l; ++u) {
        precondition_row(s, mu, u, r + u * 9, z);
        for (int c = 0; c < 9; ++c) p[u * 9 + c] = z[c] + beta * p[u * 9 + c];
      }
    });
    if (++it % 16 == 0) progress_tick();
  }
  res.iterations = it;
  res.relative_residual = rnorm / bnorm;
  return res;
}

}  // namespace hexflow::kernels::detail
