// Micro-benchmarks of stage 3b on lattice T' meshes (every cube split into the 6 Kuhn tets, as
// TetGen splits PGP's grid cubes): template matching and the greedy selection in lanes, by tet
// count and thread count.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include <cmath>
#include <map>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/kernels/recombine/recombine.h"

namespace {
using namespace hexflow;

const TetMesh& grid(std::int64_t tets) {
  static std::map<std::int64_t, TetMesh> cache;
  auto& m = cache[tets];
  if (m.tets.empty()) {
    const auto n = static_cast<index_t>(std::cbrt(static_cast<double>(tets) / 6.0));
    m = datasets::make_structured_grid(n, n, n, 1.0);
  }
  return m;
}

void BM_Matching(benchmark::State& state) {
  const TetMesh& m = grid(state.range(0));
  const TetAdjacency adj = build_tet_adjacency(m);
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  std::size_t n = 0;
  for (auto _ : state) n = kernels::match_candidates(m, adj, {}).size();
  state.SetItemsProcessed(state.iterations() * m.tets.size());
  state.counters["tets"] = double(m.tets.size());
  state.counters["candidates"] = double(n);
}

void BM_Selection(benchmark::State& state) {
  const TetMesh& m = grid(state.range(0));
  const auto cands = kernels::match_candidates(m, build_tet_adjacency(m), {});
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  std::size_t selected = 0;
  kernels::SelectionStats st;
  for (auto _ : state) {
    const auto s = kernels::select_parallel(m.num_vertices(), cands, {}, &st);
    selected = 0;
    for (auto x : s) selected += x;
  }
  state.SetItemsProcessed(state.iterations() * cands.size());
  state.counters["candidates"] = double(cands.size());
  state.counters["selected"] = double(selected);
  state.counters["lanes"] = double(st.lanes);
  state.counters["boundary"] = double(st.boundary_candidates);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t tets : {100'000, 1'000'000})
    for (std::int64_t threads : {1, 2, 4, 8, 16}) b->Args({tets, threads});
  b->ArgNames({"tets", "threads"})->UseRealTime()->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Matching)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_Selection)->Apply(sizes)->Iterations(1);
}  // namespace

