#include "hexflow/kernels/frames/cube_rotations.h"

#include <algorithm>
#include <cmath>

namespace hexflow::kernels {

namespace {
struct Tables {
  std::array<std::array<std::uint8_t, 3>, 24> perm{};
  std::array<std::array<std::int8_t, 3>, 24> sign{};
  std::array<std::array<std::uint8_t, 24>, 24> product{};
  std::array<std::uint8_t, 24> inverse{};
  // id of (the k-th permutation in lexicographic order, sign bits b: bit d set = sign[d] -1),
  // -1 when the determinant is -1: closest_cube_rotation looks ids up instead of searching.
  std::array<std::array<std::int8_t, 8>, 6> by_perm_sign{};

  int find(const std::array<std::uint8_t, 3>& p, const std::array<std::int8_t, 3>& s) const {
    for (int i = 0; i < 24; ++i)
      if (perm[i] == p && sign[i] == s) return i;
    return -1;
  }

  Tables() {
    // Enumerate permutations in lexicographic order and sign vectors in binary order; the
    // identity comes first.
    std::array<std::uint8_t, 3> p = {0, 1, 2};
    int n = 0;
    do {
      const int inversions = (p[0] > p[1]) + (p[0] > p[2]) + (p[1] > p[2]);
      for (int bits = 0; bits < 8; ++bits) {
        const std::array<std::int8_t, 3> s = {std::int8_t(bits & 1 ? -1 : 1), std::int8_t(bits & 2 ? -1 : 1),
                                              std::int8_t(bits & 4 ? -1 : 1)};
        const int det = (inversions % 2 ? -1 : 1) * s[0] * s[1] * s[2];
        if (det != 1) continue;
        perm[n] = p;
        sign[n] = s;
        ++n;
      }
    } while (std::next_permutation(p.begin(), p.end()));
    // (AB)[d][.]: row d of A picks row perm_a[d] of B, scaled by sign_a[d].
    for (int a = 0; a < 24; ++a)
      for (int b = 0; b < 24; ++b) {
        std::array<std::uint8_t, 3> pp;
        std::array<std::int8_t, 3> ss;
        for (int d = 0; d < 3; ++d) {
          pp[d] = perm[b][perm[a][d]];
          ss[d] = std::int8_t(sign[a][d] * sign[b][perm[a][d]]);
        }
        product[a][b] = static_cast<std::uint8_t>(find(pp, ss));
      }
    for (int a = 0; a < 24; ++a)
      for (int b = 0; b < 24; ++b)
        if (product[a][b] == 0) inverse[a] = static_cast<std::uint8_t>(b);
    std::array<std::uint8_t, 3> q = {0, 1, 2};
    int k = 0;
    do {
      for (int bits = 0; bits < 8; ++bits) {
        const std::array<std::int8_t, 3> s = {std::int8_t(bits & 1 ? -1 : 1), std::int8_t(bits & 2 ? -1 : 1),
                                              std::int8_t(bits & 4 ? -1 : 1)};
        by_perm_sign[k][bits] = static_cast<std::int8_t>(find(q, s));
      }
      ++k;
    } while (std::next_permutation(q.begin(), q.end()));
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}
}  // namespace

const std::array<std::uint8_t, 3>& CubeRotation::perm() const { return tables().perm[id]; }
const std::array<std::int8_t, 3>& CubeRotation::sign() const { return tables().sign[id]; }

Eigen::Matrix3d CubeRotation::matrix() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int d = 0; d < 3; ++d) m(d, perm()[d]) = sign()[d];
  return m;
}

CubeRotation CubeRotation::inverse() const { return {tables().inverse[id]}; }
CubeRotation CubeRotation::operator*(CubeRotation o) const { return {tables().product[id][o.id]}; }

CubeRotation closest_cube_rotation(const Eigen::Matrix3d& m) {
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  static constexpr bool kOdd[6] = {false, true, true, false, false, true};
  const Tables& t = tables();
  double best = -std::numeric_limits<double>::infinity();
  int best_id = 0;
  for (int k = 0; k < 6; ++k) {
    const int* p = kPerm[k];
    int bits = 0, negatives = 0, weakest = 0;
    double a[3];
    for (int d = 0; d < 3; ++d) {
      const double v = m(d, p[d]);
      if (v < 0) bits |= 1 << d, ++negatives;
      a[d] = std::abs(v);
      if (a[d] < a[weakest]) weakest = d;
    }
    if ((negatives + kOdd[k]) % 2) {  // det -1: flip the weakest sign
      bits ^= 1 << weakest;
      a[weakest] = -a[weakest];
    }
    const double score = a[0] + a[1] + a[2];  // sum of sign * entry, in the same order as before
    const int id = t.by_perm_sign[k][bits];
    if (score > best || (score == best && id < best_id)) {
      best = score;
      best_id = id;
    }
  }
  return CubeRotation::from_index(best_id);
}

}  // namespace hexflow::kernels
