#include "hexflow/kernels/sparse/pcg.h"

#include "hexflow/engine/progress.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;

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

double dot(std::span<const float> a, std::span<const float> b) {
  return deterministic_sum(a.size(), 0.0, [&](std::size_t i) { return double{a[i]} * double{b[i]}; });
}

template <class T>
double LinearOperatorOf<T>::apply_dot(std::span<const T> x, std::span<T> y) const {
  apply(x, y);
  return dot(x, std::span<const T>(y.data(), y.size()));
}
template class LinearOperatorOf<double>;
template class LinearOperatorOf<float>;

namespace {
// A chunk of unknowns: a whole number of preconditioner blocks, about 4096 unknowns (z of one
// chunk lives on the stack).
constexpr std::size_t kChunkTarget = 4096;

struct Chunks {
  std::size_t n, len, count;
  Chunks(std::size_t n_, std::size_t block) : n(n_), len(block * std::max<std::size_t>(1, kChunkTarget / block)) {
    count = (n + len - 1) / len;
  }
  std::size_t first(std::size_t c) const { return c * len; }
  std::size_t last(std::size_t c) const { return std::min(n, (c + 1) * len); }
};

// Runs f(chunk, first, last) over all chunks in parallel.
template <class F>
void for_chunks(const Chunks& ch, F&& f) {
  oneapi::tbb::parallel_for(Range(0, ch.count, 1), [&](const Range& rr) {
    for (std::size_t c = rr.begin(); c != rr.end(); ++c) f(c, ch.first(c), ch.last(c));
  });
}

double sum_in_order(const double* v, std::size_t n) {
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += v[i];
  return s;
}

// The solver for either scalar of the directions; internal (it uses the chunk helpers above).
template <class T>
PcgResult pcg(const LinearOperatorOf<T>& a, const Preconditioner& m, std::span<const double> b,
              std::span<double> x, const PcgParams& params, PcgWorkspaceOf<T>* workspace) {
  const std::size_t n = a.size();
  HEXFLOW_ASSERT(b.size() == n && x.size() == n && m.block() >= 1 && m.block() <= kChunkTarget && n % m.block() == 0);
  PcgResult result;
  PcgWorkspaceOf<T> local;
  PcgWorkspaceOf<T>& w = workspace ? *workspace : local;
  w.r.resize(n), w.p.resize(n), w.q.resize(n);  // every entry is written before use
  const Chunks ch(n, m.block());
  w.partial.assign(3 * ch.count, 0.0);
  double *r = w.r.data(), *part = w.partial.data();
  T *p = w.p.data(), *q = w.q.data();

  // x rounded to T (a no-op for double), r = b - A x, p = z; partial sums of b.b, r.z and r.r.
  for_each_index(n, [&](std::size_t i) { p[i] = static_cast<T>(x[i]), x[i] = p[i]; });
  a.apply(w.p, w.q);
  for_chunks(ch, [&](std::size_t c, std::size_t f, std::size_t l) {
    double sb = 0, sz = 0, sr = 0;
    for (std::size_t i = f; i < l; ++i) {
      r[i] = b[i] - q[i];
      sb += b[i] * b[i];
      sr += r[i] * r[i];
    }
    double z[kChunkTarget];
    m.apply(f, l, r, z);
    for (std::size_t i = f; i < l; ++i) p[i] = static_cast<T>(z[i - f]), sz += r[i] * z[i - f];
    part[c] = sb, part[ch.count + c] = sz, part[2 * ch.count + c] = sr;
  });
  const double bnorm = std::sqrt(sum_in_order(part, ch.count));
  if (bnorm == 0) {
    for_each_index(n, [&](std::size_t i) { x[i] = 0; });
    result.converged = true;
    return result;
  }
  double rz = sum_in_order(part + ch.count, ch.count);
  double rnorm = std::sqrt(sum_in_order(part + 2 * ch.count, ch.count));
  const double target = params.tolerance * bnorm;
  int it = 0;
  while (rnorm > target && it < params.max_iterations) {
    const double pq = a.apply_dot(w.p, w.q);
    if (!(pq > 0)) break;  // A not positive definite along p (or breakdown): stop, report
    const double alpha = rz / pq;
    for_chunks(ch, [&](std::size_t c, std::size_t f, std::size_t l) {
      double z[kChunkTarget];
      double sz = 0, sr = 0;
      for (std::size_t i = f; i < l; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        sr += r[i] * r[i];
      }
      m.apply(f, l, r, z);
      for (std::size_t i = f; i < l; ++i) sz += r[i] * z[i - f];
      part[c] = sz, part[ch.count + c] = sr;
    });
    const double rz_next = sum_in_order(part, ch.count);
    const double beta = rz_next / rz;
    rz = rz_next;
    rnorm = std::sqrt(sum_in_order(part + ch.count, ch.count));
    for_chunks(ch, [&](std::size_t, std::size_t f, std::size_t l) {
      double z[kChunkTarget];
      m.apply(f, l, r, z);
      for (std::size_t i = f; i < l; ++i) p[i] = static_cast<T>(z[i - f] + beta * p[i]);
    });
    if (++it % 16 == 0) progress_tick();
  }
  result.iterations = it;
  result.relative_residual = rnorm / bnorm;
  result.converged = rnorm <= target;
  return result;
}

}  // namespace

template <class T>
PcgResult solve_pcg(const LinearOperatorOf<T>& a, const Preconditioner& m, std::span<const double> b,
                    std::span<double> x, const PcgParams& params, PcgWorkspaceOf<T>* workspace) {
  return pcg(a, m, b, x, params, workspace);
}
template PcgResult solve_pcg(const LinearOperatorOf<double>&, const Preconditioner&, std::span<const double>,
                             std::span<double>, const PcgParams&, PcgWorkspaceOf<double>*);
template PcgResult solve_pcg(const LinearOperatorOf<float>&, const Preconditioner&, std::span<const double>,
                             std::span<double>, const PcgParams&, PcgWorkspaceOf<float>*);

PcgResult solve_pcg(const LinearOperator& a, const GlobalPreconditioner& m, std::span<const double> b,
                    std::span<double> x, const PcgParams& params) {
  const std::size_t n = a.size();
  HEXFLOW_ASSERT(b.size() == n && x.size() == n);
  PcgResult result;
  std::vector<double> r(n), z(n), p(n), q(n);
  const Chunks ch(n, 1);
  std::vector<double> part(2 * ch.count, 0.0);
  // Sums of f(i) over each chunk into part[offset + chunk], then added in chunk order.
  auto chunk_sum = [&](std::size_t offset, auto&& f) {
    for_chunks(ch, [&](std::size_t c, std::size_t first, std::size_t last) {
      double s = 0;
      for (std::size_t i = first; i < last; ++i) s += f(i);
      part[offset + c] = s;
    });
    return sum_in_order(part.data() + offset, ch.count);
  };

  a.apply(x, q);
  const double bnorm = std::sqrt(chunk_sum(0, [&](std::size_t i) {
    r[i] = b[i] - q[i];
    return b[i] * b[i];
  }));
  if (bnorm == 0) {
    for_each_index(n, [&](std::size_t i) { x[i] = 0; });
    result.converged = true;
    return result;
  }
  double rnorm = std::sqrt(chunk_sum(0, [&](std::size_t i) { return r[i] * r[i]; }));
  m.apply(r, z);
  double rz = chunk_sum(0, [&](std::size_t i) {
    p[i] = z[i];
    return r[i] * z[i];
  });
  const double target = params.tolerance * bnorm;
  int it = 0;
  while (rnorm > target && it < params.max_iterations && rz > 0) {  // rz <= 0: M is not definite
    const double pq = a.apply_dot(p, q);
    if (!(pq > 0)) break;  // A not positive definite along p (or breakdown): stop, report
    const double alpha = rz / pq;
    rnorm = std::sqrt(chunk_sum(0, [&](std::size_t i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      return r[i] * r[i];
    }));
    m.apply(r, z);
    const double rz_next = chunk_sum(0, [&](std::size_t i) { return r[i] * z[i]; });
    if (!(rz_next > 0)) {  // M not positive definite along r (or r = 0): stop, report
      ++it;
      break;
    }
    const double beta = rz_next / rz;
    rz = rz_next;
    for_each_index(n, [&](std::size_t i) { p[i] = z[i] + beta * p[i]; });
    if (++it % 16 == 0) progress_tick();
  }
  result.iterations = it;
  result.relative_residual = rnorm / bnorm;
  result.converged = rnorm <= target;
  return result;
}

PcgResult solve_pcg(const LinearOperator& a, std::span<const double> inv_diag, std::span<const double> b,
                    std::span<double> x, const PcgParams& params, PcgWorkspace* workspace) {
  HEXFLOW_ASSERT(inv_diag.size() == a.size());
  return solve_pcg(a, JacobiPreconditioner(inv_diag), b, x, params, workspace);
}

}  // namespace hexflow::kernels
