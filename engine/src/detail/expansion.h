/// detail: exact floating-point expansion arithmetic (Shewchuk, "Adaptive precision floating-point
/// arithmetic and fast robust geometric predicates", 1997): a value is a sum of non-overlapping
/// doubles, so sums and products of doubles are represented without rounding.
///
/// Expansions live on the stack with a capacity fixed at compile time: the exact predicates run
/// millions of times on inputs with many coplanar faces (CAD parts), and a heap vector per
/// intermediate made malloc/free the larger part of their cost.
#pragma once
#include <array>
#include <cmath>
#include <cstdlib>

namespace hexflow::detail {

/// At most N components, of increasing magnitude, no zeros (the value 0 has none).
template <int N>
class Expansion {
 public:
  static constexpr int kCapacity = N;
  int size() const { return n_; }
  double operator[](int i) const { return c_[static_cast<std::size_t>(i)]; }
  double& operator[](int i) { return c_[static_cast<std::size_t>(i)]; }
  void clear() { n_ = 0; }
  void resize(int n) { n_ = n; }
  void push_back(double x) {
    if (n_ == N) std::abort();  // a capacity below the bound the caller's arithmetic implies
    c_[static_cast<std::size_t>(n_++)] = x;
  }

 private:
  std::array<double, static_cast<std::size_t>(N)> c_;
  int n_ = 0;
};

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}

inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);  // exact residual of the product
}

/// e += b (Shewchuk's GROW-EXPANSION with zero elimination). In place: component i is read
/// before anything is written at index i or above.
template <int N>
void grow(Expansion<N>& e, double b) {
  double q = b;
  int k = 0;
  for (int i = 0; i < e.size(); ++i) {
    double hi;
    two_sum(q, e[i], q, hi);
    if (hi != 0) e[k++] = hi;
  }
  e.resize(k);
  if (q != 0 || k == 0) e.push_back(q);
}

/// e += f, one component of f at a time; |e + f| <= |e| + |f| components.
template <int N, int M>
void add(Expansion<N>& e, const Expansion<M>& f) {
  for (int i = 0; i < f.size(); ++i) grow(e, f[i]);
}

template <int N>
void negate(Expansion<N>& e) {
  for (int i = 0; i < e.size(); ++i) e[i] = -e[i];
}

/// h = e * b, exact: each partial product is split into its rounded value and its error
/// (at most 2 |e| components).
template <int N, int M>
void scale(const Expansion<N>& e, double b, Expansion<M>& h) {
  static_assert(M >= 2 * N);
  h.clear();
  for (int i = 0; i < e.size(); ++i) {
    double p, err;
    two_product(e[i], b, p, err);
    grow(h, err);
    grow(h, p);
  }
}

/// h = e * f (at most 2 |e| |f| components).
template <int N, int M, int K>
void multiply(const Expansion<N>& e, const Expansion<M>& f, Expansion<K>& h) {
  static_assert(K >= 2 * N * M);
  h.clear();
  Expansion<2 * N> t;
  for (int i = 0; i < f.size(); ++i) {
    scale(e, f[i], t);
    add(h, t);
  }
}

/// b - a as an exact two-term expansion.
inline Expansion<2> difference(double b, double a) {
  double x, y;
  two_sum(b, -a, x, y);
  Expansion<2> e;
  grow(e, y);
  grow(e, x);
  return e;
}

/// Sign of the value: that of its largest non-zero component.
template <int N>
int sign(const Expansion<N>& e) {
  for (int i = e.size() - 1; i >= 0; --i)
    if (e[i] != 0) return e[i] > 0 ? 1 : -1;
  return 0;
}

}  // namespace hexflow::detail
