#include "hexflow/kernels/sparse/pcg.h"

#include "hexflow/engine/progress.h"

#include <oneapi/tbb/parallel_for.h>

#include <cmath>
#include <vector>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;

// Two running sums carried through one deterministic reduction.
struct Dots2 {
  double rz = 0, rr = 0;
  Dots2 operator+(const Dots2& o) const { return {rz + o.rz, rr + o.rr}; }
  Dots2& operator+=(const Dots2& o) { return *this = *this + o; }
};

template <class F>
void for_each_index(std::size_t n, F&& f) {
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
  });
}
}  // namespace

namespace {
// The block width is a template parameter so that the inner loops unroll and vectorize.
template <std::size_t K>
void multiply_block(const CsrMatrix& a, const double* x, double* y) {
  oneapi::tbb::parallel_for(Range(0, a.rows, 512), [&](const Range& r) {
    for (std::size_t row = r.begin(); row != r.end(); ++row) {
      double acc[K] = {};
      for (std::size_t e = a.row_ptr[row]; e < a.row_ptr[row + 1]; ++e) {
        const double v = a.val[e];
        const double* in = x + std::size_t{a.col[e]} * K;
        for (std::size_t c = 0; c < K; ++c) acc[c] += v * in[c];
      }
      for (std::size_t c = 0; c < K; ++c) y[row * K + c] = acc[c];
    }
  });
}

void multiply_generic(const CsrMatrix& a, const double* x, double* y, std::size_t k) {
  oneapi::tbb::parallel_for(Range(0, a.rows, 512), [&](const Range& r) {
    for (std::size_t row = r.begin(); row != r.end(); ++row) {
      double* out = y + row * k;
      for (std::size_t c = 0; c < k; ++c) out[c] = 0;
      for (std::size_t e = a.row_ptr[row]; e < a.row_ptr[row + 1]; ++e)
        for (std::size_t c = 0; c < k; ++c) out[c] += a.val[e] * x[std::size_t{a.col[e]} * k + c];
    }
  });
}
}  // namespace

void multiply(const CsrMatrix& a, std::span<const double> x, std::span<double> y, int block) {
  HEXFLOW_ASSERT(block >= 1 && x.size() == std::size_t{a.cols} * block && y.size() == std::size_t{a.rows} * block);
  switch (block) {
    case 1: multiply_block<1>(a, x.data(), y.data()); break;
    case 9: multiply_block<9>(a, x.data(), y.data()); break;
    default: multiply_generic(a, x.data(), y.data(), static_cast<std::size_t>(block));
  }
}

void CsrOperator::apply(std::span<const double> x, std::span<double> y) const { multiply(a_, x, y, block_); }

std::vector<double> diagonal(const CsrMatrix& a) {
  std::vector<double> d(a.rows, 0.0);
  for_each_index(a.rows, [&](std::size_t row) {
    for (std::size_t e = a.row_ptr[row]; e < a.row_ptr[row + 1]; ++e)
      if (a.col[e] == row) d[row] = a.val[e];
  });
  return d;
}

double dot(std::span<const double> a, std::span<const double> b) {
  return deterministic_sum(a.size(), 0.0, [&](std::size_t i) { return a[i] * b[i]; });
}

PcgResult solve_pcg(const LinearOperator& a, std::span<const double> inv_diag, std::span<const double> b,
                    std::span<double> x, const PcgParams& params, PcgWorkspace* workspace) {
  const std::size_t n = a.size();
  HEXFLOW_ASSERT(b.size() == n && x.size() == n && inv_diag.size() == n);
  PcgResult result;
  const double bnorm = std::sqrt(dot(b, b));
  if (bnorm == 0) {
    for_each_index(n, [&](std::size_t i) { x[i] = 0; });
    result.converged = true;
    return result;
  }
  PcgWorkspace local;
  PcgWorkspace& w = workspace ? *workspace : local;
  for (auto* v : {&w.r, &w.z, &w.p, &w.q}) v->resize(n);  // every entry is written before use
  std::vector<double>&r = w.r, &z = w.z, &p = w.p, &q = w.q;
  a.apply(x, q);
  for_each_index(n, [&](std::size_t i) {
    r[i] = b[i] - q[i];
    z[i] = inv_diag[i] * r[i];
    p[i] = z[i];
  });
  double rz = dot(r, z);
  double rnorm = std::sqrt(dot(r, r));
  const double target = params.tolerance * bnorm;
  int it = 0;
  while (rnorm > target && it < params.max_iterations) {
    a.apply(p, q);
    const double pq = dot(p, q);
    if (!(pq > 0)) break;  // A not positive definite along p (or breakdown): stop, report
    const double alpha = rz / pq;
    // One sweep updates x, r, z and sums r.z and r.r: the vectors are read once per iteration
    // instead of three times. Same split as dot(), so the sums are as deterministic.
    const Dots2 sums = deterministic_sum(n, Dots2{}, [&](std::size_t i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      z[i] = inv_diag[i] * r[i];
      return Dots2{r[i] * z[i], r[i] * r[i]};
    });
    const double beta = sums.rz / rz;
    rz = sums.rz;
    for_each_index(n, [&](std::size_t i) { p[i] = z[i] + beta * p[i]; });
    rnorm = std::sqrt(sums.rr);
    if (++it % 16 == 0) progress_tick();
  }
  result.iterations = it;
  result.relative_residual = rnorm / bnorm;
  result.converged = rnorm <= target;
  return result;
}

}  // namespace hexflow::kernels
