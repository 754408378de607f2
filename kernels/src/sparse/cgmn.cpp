#include "hexflow/kernels/sparse/cgmn.h"

#include <oneapi/tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/progress.h"

namespace hexflow::kernels {

namespace {
constexpr int kStallChecks = 8;
}  // namespace

template <class T>
PcgResult solve_cgmn(const KaczmarzOperatorOf<T>& a, std::span<const double> b, std::span<double> x,
                     const CgmnParams& params) {
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  const std::size_t m = a.rows(), n = a.cols();
  HEXFLOW_ASSERT(b.size() == m && x.size() == n && params.omega > 0 && params.omega < 2 && params.check_every >= 1);
  PcgResult result;
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& rg) {
    for (std::size_t k = rg.begin(); k != rg.end(); ++k) x[k] = 0;
  });
  const double bb = deterministic_sum(m, 0.0, [&](std::size_t i) { return b[i] * b[i]; });
  if (!std::isfinite(bb)) {  // a NaN or an overflowing b: nothing to solve for
    result.relative_residual = std::numeric_limits<double>::quiet_NaN();
    return result;
  }
  if (bb == 0 || n == 0) {
    result.converged = bb == 0;
    result.relative_residual = bb == 0 ? 0 : 1;
    return result;
  }
  const double target = params.tolerance * params.tolerance * bb;
  // r = R b (the double sweep of 0 with b), p = r; w is the swept copy of p. q = (I - Q) p is
  // p - w, recomputed where needed instead of stored.
  std::vector<T> w(n, T{0});
  std::vector<double> r(n), p(n);
  a.sweep(w, b, params.omega, true);
  a.sweep(w, b, params.omega, false);
  double rr = deterministic_sum(n, 0.0, [&](std::size_t k) {
    p[k] = r[k] = double{w[k]};
    return r[k] * r[k];
  });
  double res2 = bb, best = bb;
  int it = 0, stalled = 0;
  while (rr > 0 && it < params.max_iterations) {
    a.sweep(w, {}, params.omega, true);
    a.sweep(w, {}, params.omega, false);
    const double pq = deterministic_sum(n, 0.0, [&](std::size_t k) { return p[k] * (p[k] - double{w[k]}); });
    if (!(pq > 0)) break;  // p is (up to rounding) in the kernel of A: nothing left to gain
    const double alpha = rr / pq;
    const double rr_next = deterministic_sum(n, 0.0, [&](std::size_t k) {
      x[k] += alpha * p[k];
      r[k] -= alpha * (p[k] - double{w[k]});
      return r[k] * r[k];
    });
    const double beta = rr_next / rr;
    rr = rr_next;
    // p is rounded to T as w is: x moves along exactly the p whose image (I - Q) p = p - w is.
    oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& rg) {
      for (std::size_t k = rg.begin(); k != rg.end(); ++k) {
        w[k] = static_cast<T>(r[k] + beta * p[k]);
        p[k] = double{w[k]};
      }
    });
    ++it;
    if (it % 16 == 0) progress_tick();
    if (it % params.check_every == 0) {
      res2 = a.residual_norm2(x, b);
      if (res2 <= target) break;
      // A floor of the rounding (float sweeps on an ill-conditioned A): no lower residual in
      // kStallChecks checks ends the solve, not converged.
      if (res2 < best)
        best = res2, stalled = 0;
      else if (++stalled == kStallChecks)
        break;
    }
  }
  if (it % params.check_every != 0 || it == 0) res2 = a.residual_norm2(x, b);
  result.iterations = it;
  result.relative_residual = std::sqrt(res2 / bb);
  result.converged = res2 <= target;
  return result;
}

template PcgResult solve_cgmn(const KaczmarzOperatorOf<double>&, std::span<const double>, std::span<double>,
                              const CgmnParams&);
template PcgResult solve_cgmn(const KaczmarzOperatorOf<float>&, std::span<const double>, std::span<double>,
                              const CgmnParams&);

}  // namespace hexflow::kernels
