#include "hexflow/kernels/sparse/connection_amg.h"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

// Named (not anonymous): the Level members below use these types.
namespace amg_detail {

using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr std::size_t kRowGrain = 1024;

// A 2x2 block in double, row-major.
struct Block2d {
  double a00 = 0, a01 = 0, a10 = 0, a11 = 0;
};

Block2d to_double(const Block2f& b) { return {b.a00, b.a01, b.a10, b.a11}; }
Block2f to_float(const Block2d& b) {
  return {static_cast<float>(b.a00), static_cast<float>(b.a01), static_cast<float>(b.a10), static_cast<float>(b.a11)};
}
Block2d mul(const Block2d& a, const Block2d& b) {
  return {a.a00 * b.a00 + a.a01 * b.a10, a.a00 * b.a01 + a.a01 * b.a11, a.a10 * b.a00 + a.a11 * b.a10,
          a.a10 * b.a01 + a.a11 * b.a11};
}
Block2d transpose(const Block2d& a) { return {a.a00, a.a10, a.a01, a.a11}; }
Block2d neg(const Block2d& a) { return {-a.a00, -a.a01, -a.a10, -a.a11}; }
void add_to(Block2d& acc, const Block2d& b) { acc.a00 += b.a00, acc.a01 += b.a01, acc.a10 += b.a10, acc.a11 += b.a11; }
bool is_zero(const Block2f& b) { return b.a00 == 0 && b.a01 == 0 && b.a10 == 0 && b.a11 == 0; }

// The orthogonal matrix nearest to b (its polar factor): the better of the nearest rotation
// [[c, -s], [s, c]] and the nearest reflection [[c, s], [s, -c]]. The identity for a zero block.
Block2d nearest_orthogonal(const Block2d& b) {
  const double rc = b.a00 + b.a11, rs = b.a10 - b.a01;  // rotation part
  const double fc = b.a00 - b.a11, fs = b.a01 + b.a10;  // reflection part
  const double rn = std::hypot(rc, rs), fn = std::hypot(fc, fs);
  if (rn >= fn) {
    if (!(rn > 0)) return {1, 0, 0, 1};
    return {rc / rn, -rs / rn, rs / rn, rc / rn};
  }
  return {fc / fn, fs / fn, fs / fn, -fc / fn};
}

Block2d inverse(const Block2d& a) {
  const double det = a.a00 * a.a11 - a.a01 * a.a10;
  if (!(std::abs(det) > 0)) return {};
  return {a.a11 / det, -a.a01 / det, -a.a10 / det, a.a00 / det};
}

double spectral_norm(const Block2d& a) {
  // The largest singular value of a 2x2 matrix, in closed form.
  const double s = a.a00 * a.a00 + a.a01 * a.a01 + a.a10 * a.a10 + a.a11 * a.a11;
  const double det = a.a00 * a.a11 - a.a01 * a.a10;
  return std::sqrt(0.5 * (s + std::sqrt(std::max(0.0, s * s - 4 * det * det))));
}

// Aggregates the free rows of a level (serial, in row order, so the result is the same at any
// thread count): a row whose coupled rows are all still free starts an aggregate with them
// (phase 1); a row left over joins the aggregate of a coupled phase-1 row (phase 2); what is
// still left starts aggregates of its own (phase 3). A row coupled to no free row stays out
// (kInvalid, like a fixed one): its equation is its diagonal block alone, and as a one-row
// aggregate it would be carried down every level. Returns the number of aggregates, and the
// number of rows in them in `members`; agg and transport per row (z_p ~ T_p z_root).
std::size_t aggregate(std::size_t n, std::span<const std::size_t> row_ptr, std::span<const index_t> col,
                      std::span<const Block2f> off, std::span<const std::uint8_t> fixed,
                      std::vector<index_t>& agg, std::vector<Block2f>& transport, std::size_t& members) {
  agg.assign(n, kInvalid);
  transport.assign(n, Block2f{1, 0, 0, 1});
  std::vector<std::uint8_t> in_phase1(n, 0);
  auto coupled = [&](std::size_t k) {
    return !is_zero(off[k]) && (fixed.empty() || !fixed[col[k]]);
  };
  auto is_free = [&](std::size_t p) {
    if (!fixed.empty() && fixed[p]) return false;
    for (std::size_t k = row_ptr[p]; k != row_ptr[p + 1]; ++k)
      if (coupled(k)) return true;
    return false;
  };
  std::size_t count = 0;
  auto start = [&](std::size_t p, bool mark) {
    const auto id = static_cast<index_t>(count++);
    agg[p] = id;
    in_phase1[p] = mark;
    for (std::size_t k = row_ptr[p]; k != row_ptr[p + 1]; ++k) {
      if (!coupled(k) || agg[col[k]] != kInvalid) continue;
      agg[col[k]] = id;
      in_phase1[col[k]] = mark;
      // z_p = W_pq z_q with W_pq = -A_pq orthogonal, so z_q = W_pq^T z_p.
      transport[col[k]] = to_float(transpose(nearest_orthogonal(neg(to_double(off[k])))));
    }
  };
  for (std::size_t p = 0; p < n; ++p) {
    if (!is_free(p) || agg[p] != kInvalid) continue;
    bool untouched = true;
    for (std::size_t k = row_ptr[p]; k != row_ptr[p + 1] && untouched; ++k)
      if (coupled(k) && agg[col[k]] != kInvalid) untouched = false;
    if (untouched) start(p, true);
  }
  for (std::size_t p = 0; p < n; ++p) {
    if (!is_free(p) || agg[p] != kInvalid) continue;
    for (std::size_t k = row_ptr[p]; k != row_ptr[p + 1]; ++k) {
      const index_t q = col[k];
      if (!coupled(k) || !in_phase1[q]) continue;
      agg[p] = agg[q];
      transport[p] = to_float(mul(nearest_orthogonal(neg(to_double(off[k]))), to_double(transport[q])));
      break;
    }
  }
  for (std::size_t p = 0; p < n; ++p)
    if (is_free(p) && agg[p] == kInvalid) start(p, false);
  members = 0;
  for (std::size_t p = 0; p < n; ++p) members += agg[p] != kInvalid;
  return count;
}

}  // namespace amg_detail


// One level: its matrix (the finest one a view of the caller's arrays, with a scalar diagonal and
// fixed rows), its smoother, the aggregation to the next level and, below the finest, the
// cycle's vectors.
struct ConnectionAmg::Level {
  std::size_t n = 0;  // block rows
  std::span<const std::size_t> row_ptr;
  std::span<const index_t> col;
  std::span<const Block2f> off;
  std::vector<std::size_t> own_row_ptr;
  std::vector<index_t> own_col;
  std::vector<Block2f> own_off;
  std::span<const double> scalar_diag;  // the finest level: diag[p] I
  std::span<const std::uint8_t> fixed;  // the finest level: identity rows
  std::vector<amg_detail::Block2d> diag;            // the coarser levels
  std::vector<amg_detail::Block2d> smoother;        // the coarser levels: omega D_p^-1
  double omega = 1;
  // To the next level: coarse row of each row (kInvalid: fixed or uncoupled), T_p, and the members of
  // each coarse row I in increasing order, members[member_ptr[I] .. member_ptr[I + 1]).
  std::vector<index_t> agg;
  std::vector<Block2f> transport;
  std::vector<std::size_t> member_ptr;
  std::vector<index_t> members;
  // The cycle's vectors below the finest level, 2 per row: right-hand side, iterate (two, for
  // Jacobi), residual.
  mutable std::vector<double> b, x, x2, r;

  bool is_fixed(std::size_t p) const { return !fixed.empty() && fixed[p]; }
  amg_detail::Block2d diag_block(std::size_t p) const {
    if (!scalar_diag.empty()) return {scalar_diag[p], 0, 0, scalar_diag[p]};
    return diag[p];
  }

  // (A x)_p from x (coarser levels: no fixed rows).
  void row_product(std::size_t p, const double* xv, double& y0, double& y1) const {
    const amg_detail::Block2d& d = diag[p];
    const double x0 = xv[2 * p], x1 = xv[2 * p + 1];
    y0 = d.a00 * x0 + d.a01 * x1, y1 = d.a10 * x0 + d.a11 * x1;
    for (std::size_t k = row_ptr[p]; k != row_ptr[p + 1]; ++k) {
      const Block2f& a = off[k];
      const double q0 = xv[2 * std::size_t{col[k]}], q1 = xv[2 * std::size_t{col[k]} + 1];
      y0 += a.a00 * q0 + a.a01 * q1;
      y1 += a.a10 * q0 + a.a11 * q1;
    }
  }

  // r = b - A x.
  void residual() const {
    oneapi::tbb::parallel_for(amg_detail::Range(0, n, amg_detail::kRowGrain), [&](const amg_detail::Range& rr) {
      for (std::size_t p = rr.begin(); p != rr.end(); ++p) {
        double y0, y1;
        row_product(p, x.data(), y0, y1);
        r[2 * p] = b[2 * p] - y0, r[2 * p + 1] = b[2 * p + 1] - y1;
      }
    });
  }

  // One Jacobi sweep x <- x + S (b - A x), through x2.
  void sweep() const {
    oneapi::tbb::parallel_for(amg_detail::Range(0, n, amg_detail::kRowGrain), [&](const amg_detail::Range& rr) {
      for (std::size_t p = rr.begin(); p != rr.end(); ++p) {
        double y0, y1;
        row_product(p, x.data(), y0, y1);
        const double r0 = b[2 * p] - y0, r1 = b[2 * p + 1] - y1;
        const amg_detail::Block2d& s = smoother[p];
        x2[2 * p] = x[2 * p] + s.a00 * r0 + s.a01 * r1;
        x2[2 * p + 1] = x[2 * p + 1] + s.a10 * r0 + s.a11 * r1;
      }
    });
    x.swap(x2);
  }

  // x = S b: the first sweep from x = 0.
  void first_sweep() const {
    oneapi::tbb::parallel_for(amg_detail::Range(0, n, amg_detail::kRowGrain), [&](const amg_detail::Range& rr) {
      for (std::size_t p = rr.begin(); p != rr.end(); ++p) {
        const amg_detail::Block2d& s = smoother[p];
        x[2 * p] = s.a00 * b[2 * p] + s.a01 * b[2 * p + 1];
        x[2 * p + 1] = s.a10 * b[2 * p] + s.a11 * b[2 * p + 1];
      }
    });
  }
};

// The coarsest level: its free rows' matrix factored densely, or its block diagonal inverted
// where coarsening stalled above kMaxDenseRows or the dense factor failed (not definite).
struct ConnectionAmg::Coarsest {
  static constexpr std::size_t kMaxDenseRows = 600;
  std::vector<index_t> free_rows;
  Eigen::LLT<Eigen::MatrixXd> llt;
  std::vector<amg_detail::Block2d> inv_diag;  // when not dense

  void factor(const ConnectionAmg::Level& l) {
    free_rows.clear();
    for (std::size_t p = 0; p < l.n; ++p)
      if (!l.is_fixed(p)) free_rows.push_back(static_cast<index_t>(p));
    if (free_rows.size() > kMaxDenseRows) {
      inv_diag.resize(free_rows.size());
      for (std::size_t i = 0; i < free_rows.size(); ++i) inv_diag[i] = amg_detail::inverse(l.diag_block(free_rows[i]));
      return;
    }
    std::vector<index_t> slot(l.n, kInvalid);
    for (std::size_t i = 0; i < free_rows.size(); ++i) slot[free_rows[i]] = static_cast<index_t>(i);
    const auto m = static_cast<Eigen::Index>(2 * free_rows.size());
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(m, m);
    for (std::size_t i = 0; i < free_rows.size(); ++i) {
      const std::size_t p = free_rows[i];
      const auto r = static_cast<Eigen::Index>(2 * i);
      const amg_detail::Block2d d = l.diag_block(p);
      dense(r, r) = d.a00, dense(r, r + 1) = d.a01, dense(r + 1, r) = d.a10, dense(r + 1, r + 1) = d.a11;
      for (std::size_t k = l.row_ptr[p]; k != l.row_ptr[p + 1]; ++k) {
        if (slot[l.col[k]] == kInvalid) continue;  // a fixed column (its block is zero)
        const auto c = static_cast<Eigen::Index>(2 * std::size_t{slot[l.col[k]]});
        const Block2f& e = l.off[k];
        dense(r, c) = e.a00, dense(r, c + 1) = e.a01, dense(r + 1, c) = e.a10, dense(r + 1, c + 1) = e.a11;
      }
    }
    if (m == 0) return;
    llt.compute(dense);
    if (llt.info() != Eigen::Success) {  // float rounding cost definiteness: the block diagonal
      inv_diag.resize(free_rows.size());
      for (std::size_t i = 0; i < free_rows.size(); ++i) inv_diag[i] = amg_detail::inverse(l.diag_block(free_rows[i]));
    }
  }

  // x = A^-1 b on the free rows (approximately, where not dense), x = b on the fixed ones.
  void solve(const ConnectionAmg::Level& l, const double* b, double* x) const {
    for (std::size_t p = 0; p < l.n; ++p)
      if (l.is_fixed(p)) x[2 * p] = b[2 * p], x[2 * p + 1] = b[2 * p + 1];
    if (free_rows.empty()) return;
    if (!inv_diag.empty()) {
      for (std::size_t i = 0; i < free_rows.size(); ++i) {
        const std::size_t p = free_rows[i];
        const amg_detail::Block2d& d = inv_diag[i];
        const double b0 = b[2 * p], b1 = b[2 * p + 1];
        x[2 * p] = d.a00 * b0 + d.a01 * b1, x[2 * p + 1] = d.a10 * b0 + d.a11 * b1;
      }
      return;
    }
    const auto m = static_cast<Eigen::Index>(2 * free_rows.size());
    Eigen::VectorXd rhs(m);
    for (std::size_t i = 0; i < free_rows.size(); ++i)
      rhs[static_cast<Eigen::Index>(2 * i)] = b[2 * std::size_t{free_rows[i]}],
      rhs[static_cast<Eigen::Index>(2 * i + 1)] = b[2 * std::size_t{free_rows[i]} + 1];
    const Eigen::VectorXd sol = llt.solve(rhs);
    for (std::size_t i = 0; i < free_rows.size(); ++i)
      x[2 * std::size_t{free_rows[i]}] = sol[static_cast<Eigen::Index>(2 * i)],
                           x[2 * std::size_t{free_rows[i]} + 1] = sol[static_cast<Eigen::Index>(2 * i + 1)];
  }
};

namespace amg_detail {

// The Gershgorin bound of D^-1 A's spectrum: max over rows of sum_q |D_p^-1 A_pq|_2 (with the
// diagonal's 1). A maximum, so the same at any split of the rows.
double gershgorin(const ConnectionAmg::Level& f) {
  return oneapi::tbb::parallel_reduce(
      amg_detail::Range(0, f.n, amg_detail::kRowGrain), 1.0,
      [&](const amg_detail::Range& rr, double m) {
        for (std::size_t p = rr.begin(); p != rr.end(); ++p) {
          if (f.is_fixed(p)) continue;
          const amg_detail::Block2d di = amg_detail::inverse(f.diag_block(p));
          double s = 1;
          for (std::size_t k = f.row_ptr[p]; k != f.row_ptr[p + 1]; ++k) s += amg_detail::spectral_norm(amg_detail::mul(di, amg_detail::to_double(f.off[k])));
          m = std::max(m, s);
        }
        return m;
      },
      [](double x, double y) { return std::max(x, y); });
}

// Members of each aggregate, in increasing row order.
void list_members(ConnectionAmg::Level& f, std::size_t nc) {
  f.member_ptr.assign(nc + 1, 0);
  for (std::size_t p = 0; p < f.n; ++p)
    if (f.agg[p] != kInvalid) ++f.member_ptr[f.agg[p] + 1];
  std::partial_sum(f.member_ptr.begin(), f.member_ptr.end(), f.member_ptr.begin());
  f.members.resize(f.member_ptr[nc]);
  std::vector<std::size_t> fill(f.member_ptr.begin(), f.member_ptr.end() - 1);
  for (std::size_t p = 0; p < f.n; ++p)
    if (f.agg[p] != kInvalid) f.members[fill[f.agg[p]]++] = static_cast<index_t>(p);
}

// The Galerkin matrix P^T A P of level f's aggregation: A_IJ = sum over p in I, q in J of
// T_p^T A_pq T_q, the diagonal block too. Each row is summed in a fixed order (members, then
// their entries; the distinct columns found with a per-thread marker), then the blocks below the
// diagonal are replaced by the transposes of their mirrors (exact symmetry in float).
void galerkin(const ConnectionAmg::Level& f, ConnectionAmg::Level& c) {
  const std::size_t nc = c.n;
  c.own_row_ptr.assign(nc + 1, 0);
  c.diag.resize(nc);
  struct Scratch {
    std::vector<index_t> seen, pos;
    std::vector<std::pair<index_t, amg_detail::Block2d>> row;
  };
  oneapi::tbb::enumerable_thread_specific<Scratch> scratch(
      [nc] { return Scratch{std::vector<index_t>(nc, kInvalid), std::vector<index_t>(nc, 0), {}}; });
  // Row I's blocks in column order into s.row; returns the diagonal block.
  auto build_row = [&](std::size_t I, Scratch& s) {
    s.row.clear();
    amg_detail::Block2d d{};
    for (std::size_t m = f.member_ptr[I]; m != f.member_ptr[I + 1]; ++m) {
      const index_t p = f.members[m];
      const amg_detail::Block2d tp = amg_detail::to_double(f.transport[p]), tpt = amg_detail::transpose(tp);
      amg_detail::add_to(d, amg_detail::mul(tpt, amg_detail::mul(f.diag_block(p), tp)));
      for (std::size_t k = f.row_ptr[p]; k != f.row_ptr[p + 1]; ++k) {
        const index_t q = f.col[k];
        if (amg_detail::is_zero(f.off[k]) || f.agg[q] == kInvalid) continue;
        const index_t J = f.agg[q];
        const amg_detail::Block2d v = amg_detail::mul(tpt, amg_detail::mul(amg_detail::to_double(f.off[k]), amg_detail::to_double(f.transport[q])));
        if (J == I) {
          amg_detail::add_to(d, v);
        } else if (s.seen[J] != I) {
          s.seen[J] = static_cast<index_t>(I);
          s.pos[J] = static_cast<index_t>(s.row.size());
          s.row.emplace_back(J, v);
        } else {
          amg_detail::add_to(s.row[s.pos[J]].second, v);
        }
      }
    }
    for (const auto& e : s.row) s.seen[e.first] = kInvalid;  // the next pass may build row I again
    std::sort(s.row.begin(), s.row.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    return d;
  };
  oneapi::tbb::parallel_for(amg_detail::Range(0, nc, 256), [&](const amg_detail::Range& rr) {
    Scratch& s = scratch.local();
    for (std::size_t I = rr.begin(); I != rr.end(); ++I) {
      build_row(I, s);
      c.own_row_ptr[I + 1] = s.row.size();
    }
  });
  std::partial_sum(c.own_row_ptr.begin(), c.own_row_ptr.end(), c.own_row_ptr.begin());
  c.own_col.resize(c.own_row_ptr[nc]);
  c.own_off.resize(c.own_row_ptr[nc]);
  oneapi::tbb::parallel_for(amg_detail::Range(0, nc, 256), [&](const amg_detail::Range& rr) {
    Scratch& s = scratch.local();
    for (std::size_t I = rr.begin(); I != rr.end(); ++I) {
      const amg_detail::Block2d d = build_row(I, s);
      const double sym = 0.5 * (d.a01 + d.a10);
      c.diag[I] = {d.a00, sym, sym, d.a11};
      std::size_t k = c.own_row_ptr[I];
      for (const auto& [J, v] : s.row) c.own_col[k] = J, c.own_off[k++] = amg_detail::to_float(v);
    }
  });
  oneapi::tbb::parallel_for(amg_detail::Range(0, nc, 256), [&](const amg_detail::Range& rr) {
    for (std::size_t I = rr.begin(); I != rr.end(); ++I)
      for (std::size_t k = c.own_row_ptr[I]; k != c.own_row_ptr[I + 1]; ++k) {
        const index_t J = c.own_col[k];
        if (J > I) break;
        const auto first = c.own_col.begin() + static_cast<std::ptrdiff_t>(c.own_row_ptr[J]);
        const auto last = c.own_col.begin() + static_cast<std::ptrdiff_t>(c.own_row_ptr[J + 1]);
        const auto it = std::lower_bound(first, last, static_cast<index_t>(I));
        HEXFLOW_ASSERT(it != last && *it == I);  // the Galerkin pattern of a symmetric pattern
        const Block2f& u = c.own_off[static_cast<std::size_t>(it - c.own_col.begin())];
        c.own_off[k] = {u.a00, u.a10, u.a01, u.a11};
      }
  });
  c.row_ptr = c.own_row_ptr, c.col = c.own_col, c.off = c.own_off;
}

}  // namespace amg_detail

ConnectionAmg::ConnectionAmg(const ConnectionMatrixView& a, const ConnectionAmgParams& params)
    : coarsest_(std::make_unique<Coarsest>()), sweeps_(std::max(1, params.sweeps)) {
  const std::size_t n0 = a.diag.size();
  HEXFLOW_ASSERT(a.row_ptr.size() == n0 + 1 && a.col.size() == a.off.size() && a.fixed.size() == n0);
  for (std::size_t p = 0; p < n0; ++p) HEXFLOW_ASSERT(a.fixed[p] || a.diag[p] > 0);
  {
    auto fine = std::make_unique<Level>();
    fine->n = n0;
    fine->row_ptr = a.row_ptr, fine->col = a.col, fine->off = a.off;
    fine->scalar_diag = a.diag, fine->fixed = a.fixed;
    fine->omega = params.fine_weight;
    levels_.push_back(std::move(fine));
  }
  while (levels_.back()->n > params.coarsest_rows) {
    Level& f = *levels_.back();
    std::size_t members = 0;
    const std::size_t nc = amg_detail::aggregate(f.n, f.row_ptr, f.col, f.off, f.fixed, f.agg, f.transport, members);
    if (nc == 0 || 5 * nc > 4 * members) break;  // nothing left to coarsen, or hardly coarsening
    amg_detail::list_members(f, nc);
    auto c = std::make_unique<Level>();
    c->n = nc;
    amg_detail::galerkin(f, *c);
    // The smoother: omega D^-1 with omega = (4/3) / (the Gershgorin bound of D^-1 A).
    c->omega = (4.0 / 3.0) / amg_detail::gershgorin(*c);
    c->smoother.resize(nc);
    for (std::size_t p = 0; p < nc; ++p) {
      const amg_detail::Block2d di = amg_detail::inverse(c->diag[p]);
      c->smoother[p] = {c->omega * di.a00, c->omega * di.a01, c->omega * di.a10, c->omega * di.a11};
    }
    c->b.assign(2 * nc, 0.0), c->x.assign(2 * nc, 0.0), c->x2.assign(2 * nc, 0.0), c->r.assign(2 * nc, 0.0);
    levels_.push_back(std::move(c));
  }
  // A finest level that did not coarsen keeps no aggregation.
  if (levels_.size() == 1) levels_.front()->agg.clear(), levels_.front()->transport.clear();
  coarsest_->factor(*levels_.back());
}

ConnectionAmg::~ConnectionAmg() = default;

std::size_t ConnectionAmg::size() const { return 2 * levels_.front()->n; }

std::vector<std::size_t> ConnectionAmg::level_rows() const {
  std::vector<std::size_t> out;
  for (const auto& l : levels_) out.push_back(l->n);
  return out;
}

std::vector<std::size_t> ConnectionAmg::level_blocks() const {
  std::vector<std::size_t> out;
  for (const auto& l : levels_) out.push_back(l->col.size());
  return out;
}

// Restriction into level l + 1's right-hand side: b_I = sum over members p of T_p^T r_p.
void ConnectionAmg::restrict_to(std::size_t l, const double* r) const {
  const Level& f = *levels_[l];
  const Level& c = *levels_[l + 1];
  oneapi::tbb::parallel_for(amg_detail::Range(0, c.n, amg_detail::kRowGrain), [&](const amg_detail::Range& rr) {
    for (std::size_t I = rr.begin(); I != rr.end(); ++I) {
      double b0 = 0, b1 = 0;
      for (std::size_t m = f.member_ptr[I]; m != f.member_ptr[I + 1]; ++m) {
        const std::size_t p = f.members[m];
        const Block2f& t = f.transport[p];
        b0 += t.a00 * r[2 * p] + t.a10 * r[2 * p + 1];
        b1 += t.a01 * r[2 * p] + t.a11 * r[2 * p + 1];
      }
      c.b[2 * I] = b0, c.b[2 * I + 1] = b1;
    }
  });
}

// The V-cycle below the finest level: x = M_l^-1 b on level l.
void ConnectionAmg::cycle(std::size_t l) const {
  const Level& f = *levels_[l];
  if (l + 1 == levels_.size()) {
    coarsest_->solve(f, f.b.data(), f.x.data());
    return;
  }
  f.first_sweep();
  for (int s = 1; s < sweeps_; ++s) f.sweep();
  f.residual();
  restrict_to(l, f.r.data());
  cycle(l + 1);
  const Level& c = *levels_[l + 1];
  oneapi::tbb::parallel_for(amg_detail::Range(0, f.n, kGrainCheap), [&](const amg_detail::Range& rr) {
    for (std::size_t p = rr.begin(); p != rr.end(); ++p) {
      if (f.agg[p] == kInvalid) continue;  // an uncoupled row: the smoother's alone
      const std::size_t I = f.agg[p];
      const Block2f& t = f.transport[p];
      f.x[2 * p] += t.a00 * c.x[2 * I] + t.a01 * c.x[2 * I + 1];
      f.x[2 * p + 1] += t.a10 * c.x[2 * I] + t.a11 * c.x[2 * I + 1];
    }
  });
  for (int s = 0; s < sweeps_; ++s) f.sweep();
}

// The finest level is additive: z = S r + P M_1^-1 P^T r with S = omega D^-1. Smoothing it
// before and after the coarse correction (multiplicatively) would cost two products with the
// fine matrix per application, each as dear as CG's own, for ~30% fewer iterations.
void ConnectionAmg::apply(std::span<const double> r, std::span<double> z) const {
  const Level& f = *levels_.front();
  HEXFLOW_ASSERT(r.size() == 2 * f.n && z.size() == 2 * f.n);
  if (levels_.size() == 1) {
    coarsest_->solve(f, r.data(), z.data());
    return;
  }
  restrict_to(0, r.data());
  cycle(1);
  const Level& c = *levels_[1];
  oneapi::tbb::parallel_for(amg_detail::Range(0, f.n, kGrainCheap), [&](const amg_detail::Range& rr) {
    for (std::size_t p = rr.begin(); p != rr.end(); ++p) {
      if (f.is_fixed(p)) {
        z[2 * p] = r[2 * p], z[2 * p + 1] = r[2 * p + 1];
        continue;
      }
      if (f.agg[p] == kInvalid) {  // an uncoupled row: its diagonal solves it
        z[2 * p] = r[2 * p] / f.scalar_diag[p], z[2 * p + 1] = r[2 * p + 1] / f.scalar_diag[p];
        continue;
      }
      const double s = f.omega / f.scalar_diag[p];
      const std::size_t I = f.agg[p];
      const Block2f& t = f.transport[p];
      z[2 * p] = s * r[2 * p] + t.a00 * c.x[2 * I] + t.a01 * c.x[2 * I + 1];
      z[2 * p + 1] = s * r[2 * p + 1] + t.a10 * c.x[2 * I] + t.a11 * c.x[2 * I + 1];
    }
  });
}

}  // namespace hexflow::kernels
