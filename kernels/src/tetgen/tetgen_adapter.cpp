#include "tetgen_adapter.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <cstdint>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/hash.h"
#include "tetgen_assert.h"
#include "tetgen_exactinit.h"

#ifndef TETLIBRARY
#define TETLIBRARY
#endif
#include <tetgen.h>

namespace hexflow::kernels::detail {

namespace {
std::mutex& tetgen_mutex() {
  static std::mutex m;
  return m;
}

// A failed TetGen assertion (tetgen_assert.cpp), where no other point order is tried or left.
[[noreturn]] void rethrow_assertion(const TetgenAssertion& a) {
  const std::string file = a.file ? a.file : "?";
  throw GeometryError(std::string("TetGen stopped on a degenerate configuration of the points (its assertion `") +
                      (a.expression ? a.expression : "?") + "' at " + file.substr(file.find_last_of('/') + 1) + ":" +
                      std::to_string(a.line) + ")");
}

// TetGen's terminatetetgen() codes (tetgen.h).
[[noreturn]] void rethrow_tetgen(int code) {
  switch (code) {
    case 1: throw GeometryError("TetGen ran out of memory");
    case 3: throw GeometryError("the surface intersects itself (TetGen found a self-intersection)");
    case 4: throw GeometryError("the surface has a feature too small for TetGen's tolerance");
    case 5: throw GeometryError("the surface has two very close but distinct facets (TetGen)");
    case 10: throw GeometryError("TetGen found an input error (duplicate or degenerate facets)");
    default: throw InternalError("TetGen failed with code " + std::to_string(code), std::source_location::current());
  }
}

void fill_points(tetgenio& in, const std::vector<Vec3>& points) {
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(points.size());
  in.pointlist = new REAL[3 * points.size()];
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int d = 0; d < 3; ++d) in.pointlist[3 * i + d] = points[i][d];
}

}  // namespace

// TetGen asserts (aborts) on a flat bounding box and fails on coplanar points: refuse both
// first. Exact orient3d against a non-collinear triple finds any off-plane point.
bool points_span_3d(const std::vector<Vec3>& points) {
  if (points.empty()) return false;
  const Vec3& a = points[0];
  std::size_t ib = 0, ic = 0;
  for (std::size_t i = 1; i < points.size() && !ib; ++i)
    if (points[i] != a) ib = i;
  if (!ib) return false;
  for (std::size_t i = 1; i < points.size() && !ic; ++i)
    if ((points[ib] - a).cross(points[i] - a).squaredNorm() > 0) ic = i;
  if (!ic) return false;
  for (const Vec3& p : points)
    if (orient3d(a, points[ib], points[ic], p) != 0) return (bounding_box(points).extent().array() > 0).all();
  return false;
}

namespace {
// The Delaunay run itself; the caller holds tetgen_mutex(). A failed assertion is a GeometryError.
std::vector<Tet> delaunay_locked(const std::vector<Vec3>& points, const char* switches) {
  if (points.size() < 4) throw GeometryError("a Delaunay tetrahedralization needs at least 4 points");
  if (points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 3))
    throw GeometryError("too many points for TetGen");
  if (!points_span_3d(points)) throw GeometryError("the points are coplanar: they have no Delaunay tetrahedralization");
  tetgenio in, out;
  fill_points(in, points);  // tetgenio's destructor delete[]s the list
  std::string sw = switches;
  link_tetgen_assertions();
  try {
    tetrahedralize(sw.data(), &in, &out);
  } catch (int code) {
    if (code == 10 || code == 4) throw GeometryError("the points are degenerate (all coplanar?): no Delaunay tetrahedra");
    rethrow_tetgen(code);
  } catch (const TetgenAssertion& a) {
    rethrow_assertion(a);
  }
  if (out.numberoftetrahedra > 0 && out.numberofcorners != 4)
    throw InternalError("TetGen returned non-linear tets", std::source_location::current());
  if (out.numberofpoints != in.numberofpoints)
    throw InternalError("TetGen changed the point count of a Delaunay run", std::source_location::current());
  std::vector<Tet> tets(static_cast<std::size_t>(out.numberoftetrahedra));
  const int base = out.firstnumber;
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (std::size_t k = 0; k < 4; ++k) {
      const int v = out.tetrahedronlist[4 * t + k] - base;
      if (v < 0 || v >= out.numberofpoints)
        throw InternalError("TetGen returned an out-of-range vertex", std::source_location::current());
      tets[t][k] = static_cast<index_t>(v);
    }
  return tets;
}
}  // namespace

std::vector<Tet> run_tetgen_delaunay(const std::vector<Vec3>& points) {
  std::lock_guard<std::mutex> lock(tetgen_mutex());
  return delaunay_locked(points, "QJ");
}

bool tetgen_runs_concurrently() {
  // Whether hexflow's exactinit() takes TetGen's place (tetgen_exactinit.cpp): one small run
  // must go through it. Decided once, before any concurrent run.
  static const bool yes = [] {
    const std::vector<Vec3> tet{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.3, 0.3, 0.3)};
    std::lock_guard<std::mutex> lock(tetgen_mutex());
    const std::uint64_t before = tetgen_exactinit_calls();
    try {
      delaunay_locked(tet, "QJ");
    } catch (const Error&) {
      return false;
    }
    return tetgen_exactinit_calls() == before + 1;
  }();
  return yes;
}

std::vector<std::optional<std::vector<Tet>>> run_tetgen_delaunays(const std::vector<std::vector<Vec3>>& sets) {
  std::vector<std::optional<std::vector<Tet>>> out(sets.size());
  const bool concurrent = tetgen_runs_concurrently();
  // TetGen's shared state: its predicates' globals, which exactinit() rewrites at the start of
  // every run (tetgen_exactinit.cpp keeps them for the runs here: no static filter, -X1);
  // tetgenmesh's static tables, which inittables() rewrites at the start of every run with the
  // same values (aligned ints: a formal race, harmless with this libtet; TSan does not see into
  // it); and rand(), which shuffles the insertion order (so the tets come in an order that
  // depends on the overlap; the tets themselves do not, for points in general position). No
  // other TetGen run may overlap these: the lock is held throughout, and the runs are isolated
  // so that this thread takes no outside task that would wait for the lock.
  std::lock_guard<std::mutex> lock(tetgen_mutex());
  auto run = [&](std::size_t i) {
    try {
      out[i] = delaunay_locked(sets[i], "QJX1");
    } catch (const Error&) {
      out[i].reset();  // the caller falls back on one run of the union
    }
  };
  if (!concurrent) {
    for (std::size_t i = 0; i < sets.size(); ++i) run(i);
    return out;
  }
  oneapi::tbb::this_task_arena::isolate(
      [&] { oneapi::tbb::parallel_for(std::size_t{0}, sets.size(), std::size_t{1}, [&](std::size_t i) { run(i); }); });
  return out;
}

namespace {
// One TetGen run of the PLC with the points handed over in `order` (TetGen's point i is
// points[order[i]]); the result is numbered like `points` again. A failed TetGen assertion
// propagates as TetgenAssertion.
TetgenRun run_plc_once(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const std::string& switches,
                       const std::vector<Vec3>& holes, const std::vector<index_t>& order) {
  const std::size_t n = points.size();
  std::vector<index_t> rank(n);
  for (std::size_t i = 0; i < n; ++i) rank[order[i]] = static_cast<index_t>(i);
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(n);
  // tetgenio's destructor delete[]s these arrays, so they are allocated with new[].
  in.pointlist = new REAL[3 * n];
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) in.pointlist[3 * i + d] = points[order[i]][d];
  in.numberoffacets = static_cast<int>(triangles.size());
  in.facetlist = new tetgenio::facet[triangles.size()];
  in.facetmarkerlist = nullptr;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    facet.numberofholes = 0;
    facet.holelist = nullptr;
    tetgenio::polygon& poly = facet.polygonlist[0];
    poly.numberofvertices = 3;
    poly.vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) poly.vertexlist[k] = static_cast<int>(rank[triangles[f][k]]);
  }

  in.numberofholes = static_cast<int>(holes.size());
  in.holelist = holes.empty() ? nullptr : new REAL[3 * holes.size()];
  for (std::size_t h = 0; h < holes.size(); ++h)
    for (int d = 0; d < 3; ++d) in.holelist[3 * h + d] = holes[h][d];

  std::string sw = switches;
  {
    std::lock_guard<std::mutex> lock(tetgen_mutex());
    link_tetgen_assertions();
    try {
      tetrahedralize(sw.data(), &in, &out);
    } catch (int code) {
      rethrow_tetgen(code);
    }
  }

  TetgenRun run;
  if (out.numberofcorners != 4 && out.numberoftetrahedra > 0)
    throw InternalError("TetGen returned non-linear tets", std::source_location::current());
  // TetGen drops input points it finds coincident: the input's fault, said in its terms.
  if (out.numberofpoints < in.numberofpoints)
    throw GeometryError("TetGen merged " + std::to_string(in.numberofpoints - out.numberofpoints) +
                        " input points with others at (nearly) the same position: the solid touches itself or repeats vertices");
  // Input points back in their own numbering, Steiner points (TetGen appends them) after.
  auto ours = [&](int v) { return v < static_cast<int>(n) ? order[static_cast<std::size_t>(v)] : static_cast<index_t>(v); };
  run.points_out.resize(static_cast<std::size_t>(out.numberofpoints));
  for (int i = 0; i < out.numberofpoints; ++i)
    run.points_out[ours(i)] = Vec3(out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]);
  run.tets_out.resize(static_cast<std::size_t>(out.numberoftetrahedra));
  const int base = out.firstnumber;
  for (int t = 0; t < out.numberoftetrahedra; ++t)
    for (int k = 0; k < 4; ++k) {
      const int v = out.tetrahedronlist[4 * t + k] - base;
      if (v < 0 || v >= out.numberofpoints)
        throw InternalError("TetGen returned an out-of-range vertex", std::source_location::current());
      run.tets_out[t][k] = ours(v);
    }
  return run;
}
}  // namespace

// TetGen's symbolic perturbation ranks co-spherical points by their index, and for some orders
// its own assertion fails (a cube with one corner pulled up: insphere_s's `oriB != 0.0` in the
// initial Delaunay). Such a run is retried with the points in other orders, fixed pseudo-random
// ones (Fisher-Yates on a fixed hash), so the result stays a function of the input alone.
TetgenRun run_tetgen_plc(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const std::string& switches,
                         const std::vector<Vec3>& holes) {
  constexpr int kOrders = 4;
  std::vector<index_t> order(points.size());
  for (int attempt = 0;; ++attempt) {
    std::iota(order.begin(), order.end(), index_t{0});
    for (std::size_t i = order.size(); attempt > 0 && i > 1; --i)
      std::swap(order[i - 1], order[splitmix64(static_cast<std::uint64_t>(attempt) << 40 ^ i) % i]);
    try {
      return run_plc_once(points, triangles, switches, holes, order);
    } catch (const TetgenAssertion& a) {
      if (attempt + 1 == kOrders) rethrow_assertion(a);
    }
  }
}

}  // namespace hexflow::kernels::detail
