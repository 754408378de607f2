// Debian's libtet keeps TetGen's assert()s, and a few fire on degenerate inputs instead of an
// error code (insphere_s's `oriB != 0.0` on co-spherical points with three collinear ones, found
// by fuzzing `hexflow mesh`): abort() would kill the whole run with no clear message. glibc's
// assert() calls __assert_fail; this definition, exported by the executable because libtet
// refers to it, takes its place. A TetGen assertion becomes an exception that unwinds out of
// tetrahedralize() (TetGen is C++ and throws its own errors the same way; its destructors free
// its memory on the way); every other assertion keeps glibc's behaviour: the message, abort().
// No includes that declare __assert_fail (glibc declares it noexcept): no PCH, no unity build.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "tetgen_assert.h"

void hexflow::kernels::detail::link_tetgen_assertions() {}

extern "C" [[noreturn]] void __assert_fail(const char* assertion, const char* file, unsigned int line,
                                           const char* function) {
  // TetGen 1.5 is tetgen.cxx and predicates.cxx.
  if (file && (std::strstr(file, "tetgen.cxx") || std::strstr(file, "predicates.cxx")))
    throw hexflow::kernels::detail::TetgenAssertion{assertion, file, line};
  std::fprintf(stderr, "%s:%u: %s: Assertion `%s' failed.\n", file ? file : "?", line, function ? function : "?",
               assertion ? assertion : "?");
  std::abort();
}
