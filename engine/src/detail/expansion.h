/// detail: exact floating-point expansion arithmetic (Shewchuk, "Adaptive precision floating-point
/// arithmetic and fast robust geometric predicates", 1997): a value is a sum of non-overlapping
/// doubles, so sums and products of doubles are represented without rounding.
#pragma once
#include <cmath>
#include <vector>

namespace hexflow::detail {

using Expansion = std::vector<double>;  // increasing magnitude, no zeros

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}

inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);  // exact residual of the product
}

/// e + b.
inline Expansion grow(const Expansion& e, double b) {
  Expansion h;
  h.reserve(e.size() + 1);
  double q = b;
  for (double ei : e) {
    double hi;
    two_sum(q, ei, q, hi);
    if (hi != 0) h.push_back(hi);
  }
  if (q != 0 || h.empty()) h.push_back(q);
  return h;
}

inline Expansion add(Expansion e, const Expansion& f) {
  for (double fi : f) e = grow(e, fi);
  return e;
}

inline Expansion negate(Expansion e) {
  for (double& x : e) x = -x;
  return e;
}

/// e * b, exact: each partial product is split into its rounded value and its error.
inline Expansion scale(const Expansion& e, double b) {
  Expansion h;
  for (double ei : e) {
    double p, err;
    two_product(ei, b, p, err);
    h = grow(grow(h, err), p);
  }
  return h;
}

inline Expansion multiply(const Expansion& e, const Expansion& f) {
  Expansion h;
  for (double fi : f) h = add(h, scale(e, fi));
  return h;
}

/// b - a as an exact two-term expansion.
inline Expansion difference(double b, double a) {
  double x, y;
  two_sum(b, -a, x, y);
  return grow(grow({}, y), x);
}

/// Sign of the value: that of its largest non-zero component.
inline int sign(const Expansion& e) {
  for (auto it = e.rbegin(); it != e.rend(); ++it)
    if (*it != 0) return *it > 0 ? 1 : -1;
  return 0;
}

}  // namespace hexflow::detail
