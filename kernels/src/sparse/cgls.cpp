#include "hexflow/kernels/sparse/cgls.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/progress.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;

// At most this many columns per chunk (a whole number of blocks): each chunk's partial sum is
// added in chunk order, so the sums depend on the size only, not on the threads.
constexpr std::size_t kChunk = 4096;

// The fall of |r|^2 or |s|^2 that one cycle follows before r is recomputed.
constexpr double kRecurrenceRange = 1e-10;
// A cycle that lowers the true |r|^2 by less than this fraction ends the solve.
constexpr double kMinProgress = 1e-12;

std::size_t chunk_length(std::size_t block) { return block * std::max<std::size_t>(1, kChunk / block); }

// f(chunk, first, last, acc) over the column chunks in parallel, acc = (A^T y)[first, last).
template <class T, class F>
void for_transpose_chunks(const LeastSquaresOperatorOf<T>& a, std::span<const T> y, F&& f) {
  const std::size_t n = a.cols(), len = chunk_length(a.block()), count = (n + len - 1) / len;
  oneapi::tbb::parallel_for(Range(0, count, 1), [&](const Range& rr) {
    double acc[kChunk];
    for (std::size_t c = rr.begin(); c != rr.end(); ++c) {
      const std::size_t first = c * len, last = std::min(n, first + len);
      a.apply_transpose(first, last, y, acc);
      f(c, first, last, acc);
    }
  });
}

double sum_in_order(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}
}  // namespace

template <class T>
PcgResult solve_cgls(const LeastSquaresOperatorOf<T>& a, std::span<const double> b, std::span<double> x,
                     const PcgParams& params) {
  const std::size_t m = a.rows(), n = a.cols();
  const std::size_t len = chunk_length(a.block());
  HEXFLOW_ASSERT(b.size() == m && x.size() == n && a.block() >= 1 && a.block() <= kChunk && n % a.block() == 0);
  PcgResult result;
  std::vector<T> q(m), p(n);
  std::vector<double> s(n), r, partial((n + len - 1) / len, 0.0);
  const double bb = deterministic_sum(m, 0.0, [&](std::size_t i) { return b[i] * b[i]; });
  const double target = params.tolerance * params.tolerance * bb;
  double gamma = 0, gamma_start = 0, rr = bb;
  // s = A^T r, p = s, gamma = |s|^2 from r (rounded to T; it is r, not b, that is rounded, so
  // the rounding is relative to the residual).
  auto start_directions = [&](std::span<const double> res) {
    oneapi::tbb::parallel_for(Range(0, m, kGrainCheap), [&](const Range& rg) {
      for (std::size_t i = rg.begin(); i != rg.end(); ++i) q[i] = static_cast<T>(res[i]);
    });
    for_transpose_chunks<T>(a, q, [&](std::size_t c, std::size_t first, std::size_t last, const double* acc) {
      double ss = 0;
      for (std::size_t k = first; k != last; ++k) {
        s[k] = acc[k - first];
        p[k] = static_cast<T>(s[k]);
        ss += s[k] * s[k];
      }
      partial[c] = ss;
    });
    gamma = gamma_start = sum_in_order(partial);
  };
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& rg) {
    for (std::size_t k = rg.begin(); k != rg.end(); ++k) x[k] = 0;
  });
  if (!std::isfinite(bb)) {  // a NaN or an overflowing b: nothing to solve for
    result.relative_residual = std::numeric_limits<double>::quiet_NaN();
    return result;
  }
  if (bb == 0) {
    result.converged = true;
    return result;
  }
  // CGLS runs in cycles. The recurrence for |r|^2 cancels down to about 1e-16 of its starting
  // value (iterating on below that only adds noise, much of it in the kernel of A), and with
  // float directions s drifts from A^T r by the rounding of q (on an ill-conditioned A, s then
  // goes to 0 while the true residual stalls). So a cycle ends when the tolerance or the
  // iteration limit is reached, or |r|^2 or |s|^2 fell by kRecurrenceRange since its start;
  // then r = b - A x is recomputed in double and, unless that is within the tolerance, out of
  // iterations, or no better than at the cycle's start (the least-squares solution of an
  // inconsistent system, or a floor of the rounding), the next cycle starts from it.
  start_directions(b);  // r_0 = b
  double rr_start = bb;
  int it = 0;
  bool exact = true;  // rr is that of x itself, not of the recurrence
  while (true) {
    if (rr <= target || rr <= kRecurrenceRange * rr_start || gamma <= kRecurrenceRange * gamma_start ||
        it >= params.max_iterations) {
      if (!exact) {
        r.resize(m);
        a.apply_double(x, r);
        oneapi::tbb::parallel_for(Range(0, m, kGrainCheap), [&](const Range& rg) {
          for (std::size_t i = rg.begin(); i != rg.end(); ++i) r[i] = b[i] - r[i];
        });
        rr = deterministic_sum(m, 0.0, [&](std::size_t i) { return r[i] * r[i]; });
        exact = true;
      }
      if (rr <= target || it >= params.max_iterations || !(rr < (1 - kMinProgress) * rr_start)) break;
      rr_start = rr;
      start_directions(r);
      continue;
    }
    const double delta = a.apply(p, q);  // q = A p, |q|^2
    if (!(delta > 0)) {                  // breakdown (A p = 0 for p = A^T r != 0: rounding)
      gamma = 0;                         // ends the cycle
      continue;
    }
    exact = false;
    const double alpha = gamma / delta;
    for_transpose_chunks<T>(a, q, [&](std::size_t c, std::size_t first, std::size_t last, const double* acc) {
      double ss = 0;
      for (std::size_t k = first; k != last; ++k) {
        x[k] += alpha * double{p[k]};
        s[k] -= alpha * acc[k - first];
        ss += s[k] * s[k];
      }
      partial[c] = ss;
    });
    rr = std::max(0.0, rr - alpha * gamma);
    const double gamma_next = sum_in_order(partial);
    const double beta = gamma_next / gamma;
    gamma = gamma_next;
    oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& rg) {
      for (std::size_t k = rg.begin(); k != rg.end(); ++k) p[k] = static_cast<T>(s[k] + beta * double{p[k]});
    });
    if (++it % 16 == 0) progress_tick();
  }
  result.iterations = it;
  result.relative_residual = std::sqrt(rr / bb);
  result.converged = rr <= target;
  return result;
}

template class LeastSquaresOperatorOf<double>;
template class LeastSquaresOperatorOf<float>;
template PcgResult solve_cgls(const LeastSquaresOperatorOf<double>&, std::span<const double>, std::span<double>,
                              const PcgParams&);
template PcgResult solve_cgls(const LeastSquaresOperatorOf<float>&, std::span<const double>, std::span<double>,
                              const PcgParams&);

}  // namespace hexflow::kernels
