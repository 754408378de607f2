/// The 24 rotations of the cube (signed permutation matrices with det +1): exact products,
/// inverses, and the closest one to a 3x3 matrix. Shared by the frame field and PGP stages.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "hexflow/engine/cell_tables.h"

namespace hexflow::kernels {

/// A cube rotation by its index 0..23; index 0 is the identity. As a matrix,
/// R[d][perm[d]] = sign[d] and all other entries are 0.
struct CubeRotation {
  std::uint8_t id = 0;

  static constexpr int kCount = 24;
  static CubeRotation identity() { return {0}; }
  static CubeRotation from_index(int i) { return {static_cast<std::uint8_t>(i)}; }

  const std::array<std::uint8_t, 3>& perm() const;
  const std::array<std::int8_t, 3>& sign() const;
  Eigen::Matrix3d matrix() const;
  CubeRotation inverse() const;                      ///< = transpose
  CubeRotation operator*(CubeRotation other) const;  ///< matrix product, exact (table lookup)
  bool operator==(const CubeRotation&) const = default;

  /// R v (exact for integer vectors).
  template <class V>
  V apply(const V& v) const {
    V out = v;
    for (int d = 0; d < 3; ++d) out[d] = sign()[d] * v[perm()[d]];
    return out;
  }
};

/// The cube rotation R maximizing trace(R^T M), i.e. minimizing ||R - M||_F. Exact: for each
/// of the 6 permutations the signs follow the entries (the smallest one flipped when the
/// determinant would be -1); ties go to the lowest index, so the result is deterministic.
CubeRotation closest_cube_rotation(const Eigen::Matrix3d& m);

/// Paper Definition 2: the frame field turns around triangle abc when R_ab R_bc R_ca != I.
inline bool turns_around(CubeRotation r_ab, CubeRotation r_bc, CubeRotation r_ca) {
  return !(r_ab * r_bc * r_ca == CubeRotation::identity());
}

/// A tet is FF-singular when the field turns around one of its facets; rotation(a, b) gives
/// R_ab for local corners a != b (the frame stage and the edge-based classifier both use this).
template <class RotationOf>
bool tet_is_ff_singular(RotationOf&& rotation) {
  for (const auto& f : kTetFacetVerts)
    if (turns_around(rotation(f[0], f[1]), rotation(f[1], f[2]), rotation(f[2], f[0]))) return true;
  return false;
}

}  // namespace hexflow::kernels
