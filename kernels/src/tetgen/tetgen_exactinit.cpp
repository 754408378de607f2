// TetGen sets up its predicates at the start of every run with exactinit(), which rewrites the
// globals every predicate reads: epsilon and splitter are recomputed in place (from 1.0, halved
// and doubled step by step) and the static filter is scaled to that run's bounding box. Runs
// that overlap would see each other's half-computed constants. This definition, exported by
// the executable because libtet's call to exactinit() goes through its PLT (as with
// __assert_fail in tetgen_assert.cpp), takes its place: a run without the static filter (-X1,
// the only kind run_tetgen_delaunays overlaps) after another such run keeps the globals as
// they are, already right for it, so once the first of them returns nothing is rewritten; any
// other call sets them up as TetGen would. Calls are serialized.
#include "tetgen_exactinit.h"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <mutex>

namespace {
using ExactInit = void (*)(int, int, int, double, double, double);

struct State {
  std::mutex mutex;
  bool set_up = false;  // by a run without the static filter, with noexact as below
  int noexact = 0;
  std::atomic<std::uint64_t> calls{0};
};

State& state() {
  static State s;
  return s;
}

ExactInit tetgen_exactinit() {
  // libtet's own definition: the next one after this executable's.
  static const ExactInit real = reinterpret_cast<ExactInit>(dlsym(RTLD_NEXT, "_Z9exactinitiiiddd"));
  if (!real) std::abort();  // cannot happen while libtet is linked: it calls us
  return real;
}
}  // namespace

std::uint64_t hexflow::kernels::detail::tetgen_exactinit_calls() { return state().calls.load(); }

// tetgen.h's declaration (REAL is double), not included here: this file is the definition.
void exactinit(int verbose, int noexact, int nofilter, double maxx, double maxy, double maxz);

void exactinit(int verbose, int noexact, int nofilter, double maxx, double maxy, double maxz) {
  State& s = state();
  const std::lock_guard<std::mutex> lock(s.mutex);
  s.calls.fetch_add(1);
  if (nofilter && s.set_up && s.noexact == noexact) return;
  tetgen_exactinit()(verbose, noexact, nofilter, maxx, maxy, maxz);
  s.set_up = nofilter != 0;
  s.noexact = noexact;
}
