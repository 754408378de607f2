#include "hexflow/kernels/sparse/cgmn.h"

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
constexpr int kStallChecks = 8;
constexpr int kMaxCheckStretch = 4;  // checks at most 4 check_every apart

// Iterations until the next computation of |b - A x|: half the iterations the faster of two
// convergence rates predicts are still needed (the mean rate since the start, the rate since
// the last check), within [every, 4 every]. A check costs about half an iteration; checking
// every 4 took ~12% of the curl correction's solve, this ~4%, for an overshoot of at most
// 4 every - 1 iterations (fewer: the intervals shrink towards the tolerance).
int next_check_interval(double res2, double last2, double bb, double target, int it, int since, int every) {
  if (!(res2 > target) || !(res2 < last2)) return every;
  const double mean = std::log(res2 / bb) / it, recent = std::log(res2 / last2) / since;
  const double rate = std::min(mean, recent);  // log of the squared residual per iteration, < 0
  if (!(rate < 0)) return every;
  const double needed = std::log(target / res2) / rate;
  return std::clamp(static_cast<int>(needed / 2), every, kMaxCheckStretch * every);
}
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
  std::vector<T> w(n, T{0}), p(n);  // p holds T values anyway (see below): stored as T
  std::vector<double> r(n);
  a.sweep(w, b, params.omega, true);
  a.sweep(w, b, params.omega, false);
  double rr = deterministic_sum(n, 0.0, [&](std::size_t k) {
    r[k] = double{w[k]};
    p[k] = w[k];
    return r[k] * r[k];
  });
  double res2 = bb, best = bb;
  int it = 0, stalled = 0, checked = 0, next_check = params.check_every;
  bool fresh = false;  // res2 is |b - A x|^2 of the current x
  while (rr > 0 && it < params.max_iterations) {
    fresh = false;
    a.sweep(w, {}, params.omega, true);
    a.sweep(w, {}, params.omega, false);
    const double pq = deterministic_sum(n, 0.0, [&](std::size_t k) {
      const double pk = p[k];
      return pk * (pk - double{w[k]});
    });
    if (!(pq > 0)) break;  // p is (up to rounding) in the kernel of A: nothing left to gain
    const double alpha = rr / pq;
    const double rr_next = deterministic_sum(n, 0.0, [&](std::size_t k) {
      const double pk = p[k];
      x[k] += alpha * pk;
      r[k] -= alpha * (pk - double{w[k]});
      return r[k] * r[k];
    });
    const double beta = rr_next / rr;
    rr = rr_next;
    // p is rounded to T as w is: x moves along exactly the p whose image (I - Q) p = p - w is.
    oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& rg) {
      for (std::size_t k = rg.begin(); k != rg.end(); ++k) {
        w[k] = static_cast<T>(r[k] + beta * double{p[k]});
        p[k] = w[k];
      }
    });
    ++it;
    if (it % 16 == 0) progress_tick();
    if (it == next_check) {
      const double last2 = res2;
      res2 = a.residual_norm2(x, b);
      fresh = true;
      if (res2 <= target) break;
      next_check = it + next_check_interval(res2, last2, bb, target, it, it - checked, params.check_every);
      checked = it;
      // A floor of the rounding (float sweeps on an ill-conditioned A): no lower residual in
      // kStallChecks checks ends the solve, not converged.
      if (res2 < best)
        best = res2, stalled = 0;
      else if (++stalled == kStallChecks)
        break;
    }
  }
  if (!fresh) res2 = a.residual_norm2(x, b);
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
