// Micro-benchmarks of the mesh core: facet adjacency, boundary extraction, unique edges (their
// mean length, and the edge structure with its vertex lists).
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include <cmath>
#include <map>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/engine/tet_adjacency.h"

namespace {
using namespace hexflow;

// Kuhn grid with about `tets` tetrahedra, built once per size.
const TetMesh& grid(std::int64_t tets) {
  static std::map<std::int64_t, TetMesh> cache;
  auto it = cache.find(tets);
  if (it == cache.end()) {
    const auto n = static_cast<index_t>(std::lround(std::cbrt(double(tets) / 6)));
    it = cache.emplace(tets, datasets::make_structured_grid(n, n, n)).first;
  }
  return it->second;
}

void BM_TetAdjacency(benchmark::State& state) {
  const TetMesh& m = grid(state.range(0));
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(build_tet_adjacency(m));
  state.SetItemsProcessed(state.iterations() * m.tets.size());
}

void BM_ExtractBoundary(benchmark::State& state) {
  const TetMesh& m = grid(state.range(0));
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  const TetAdjacency adj = build_tet_adjacency(m);
  for (auto _ : state) benchmark::DoNotOptimize(extract_boundary(m, adj));
  state.SetItemsProcessed(state.iterations() * m.tets.size());
}

void BM_AverageEdgeLength(benchmark::State& state) {
  const TetMesh& m = grid(state.range(0));
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(average_edge_length(m));
  state.SetItemsProcessed(state.iterations() * m.tets.size());
}

// The unique edges with their vertex lists (the point set's and the curl correction's support).
void BM_MeshEdges(benchmark::State& state) {
  const TetMesh& m = grid(state.range(0));
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(build_mesh_edges(m));
  state.SetItemsProcessed(state.iterations() * m.tets.size());
}

// Grids build in a second even at 10 M tets (~1.2 GB with the adjacency): every size fits.
void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t tets : {100'000, 1'000'000, 10'000'000})
    for (std::int64_t threads : {1, 2, 4, 8, 16}) b->Args({tets, threads});
  b->ArgNames({"tets", "threads"})->UseRealTime()->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_TetAdjacency)->Apply(sizes);
BENCHMARK(BM_ExtractBoundary)->Apply(sizes);
BENCHMARK(BM_AverageEdgeLength)->Apply(sizes);
BENCHMARK(BM_MeshEdges)->Apply(sizes);
}  // namespace

