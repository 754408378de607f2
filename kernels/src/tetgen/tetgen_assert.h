/// detail: what a failed assertion inside TetGen becomes (tetgen_assert.cpp). Kept free of
/// includes: its .cpp must not see glibc's noexcept declaration of __assert_fail.
#pragma once

namespace hexflow::kernels::detail {

/// Thrown in place of TetGen's failed assertions; run_tetgen_* turn it into a GeometryError.
struct TetgenAssertion {
  const char* expression;  ///< the asserted expression (static storage in libtet)
  const char* file;        ///< TetGen's source file, as compiled (static storage)
  unsigned line;
};

/// Does nothing; calling it makes the linker take tetgen_assert.cpp (and its __assert_fail)
/// from the static library, which it would not do for libtet's reference alone.
void link_tetgen_assertions();

}  // namespace hexflow::kernels::detail
