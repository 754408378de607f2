// Micro-benchmarks of stage 1: CSR assembly of the mesh Laplacian, one block SpMV (a CG
// iteration's cost), and the whole frame field, by tet count and thread count.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include "bench_meshes.h"
#include "hexflow/engine/mesh_edges.h"
#include "hexflow/kernels/frames/frame_field.h"
#include "hexflow/kernels/sparse/csr_assembly.h"
#include "hexflow/kernels/sparse/pcg.h"

namespace {
using namespace hexflow;

std::vector<kernels::Triplet> laplacian_triplets(const MeshEdges& e) {
  std::vector<kernels::Triplet> t;
  t.reserve(4 * e.edges.size());
  for (const auto& [i, j] : e.edges) {
    t.push_back({i, i, 1});
    t.push_back({j, j, 1});
    t.push_back({i, j, -1});
    t.push_back({j, i, -1});
  }
  return t;
}

void BM_CsrAssembly(benchmark::State& state) {
  const TetMesh& m = bench::catalog_tet_mesh("cylinder", state.range(0));
  const auto triplets = laplacian_triplets(build_mesh_edges(m));
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(kernels::assemble_csr(m.num_vertices(), m.num_vertices(), triplets));
  state.SetItemsProcessed(state.iterations() * triplets.size());
  state.counters["tets"] = double(m.tets.size());
}

void BM_BlockSpmv9(benchmark::State& state) {
  const TetMesh& m = bench::catalog_tet_mesh("cylinder", state.range(0));
  const CsrMatrix a = kernels::assemble_csr(m.num_vertices(), m.num_vertices(), laplacian_triplets(build_mesh_edges(m)));
  std::vector<double> x(9 * std::size_t{a.rows}, 1.0), y(x.size());
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  for (auto _ : state) {
    kernels::multiply(a, x, y, 9);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * a.nnz() * 9);
  state.counters["tets"] = double(m.tets.size());
}

void BM_FrameField(benchmark::State& state) {
  const TetMesh& m = bench::catalog_tet_mesh("cylinder", state.range(0));
  const TetAdjacency adj = build_tet_adjacency(m);
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  kernels::FrameFieldResult r;
  for (auto _ : state) r = kernels::compute_frame_field(m, adj, {});
  state.SetItemsProcessed(state.iterations() * m.tets.size());
  state.counters["tets"] = double(m.tets.size());
  state.counters["cg_iterations"] = r.cg_iterations;
  state.counters["rounds"] = r.rounds;
}

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t tets : {100'000, 1'000'000})
    for (std::int64_t threads : {1, 2, 4, 8, 16}) b->Args({tets, threads});
  b->ArgNames({"tets", "threads"})->UseRealTime()->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_CsrAssembly)->Apply(sizes);
BENCHMARK(BM_BlockSpmv9)->Apply(sizes);
BENCHMARK(BM_FrameField)->Apply(sizes)->Iterations(1);
}  // namespace

