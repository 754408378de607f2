// The micro-benchmarks' main: Google Benchmark's, after the huge-page re-exec of hexflow's own
// main, so that the kernels are measured in the pipeline's memory regime. With 4 KiB pages the
// first touch of fresh arrays dominated some kernels on this VM (BM_MeshEdges at 1 M: 340 ms at
// 1 thread, 122 ms with huge pages) and hid their scaling.
#include <benchmark/benchmark.h>

#include <string>

#include "core_round_trip.h"
#include "hexflow/huge_pages.h"

int main(int argc, char** argv) {
  hexflow::apps::reexec_with_huge_pages(argv);  // first: nothing has run yet
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // In the context block of every run: the 2-thread numbers of memory-bound kernels follow it.
  const auto trip = hexflow::bench::core_round_trip_ns();
  benchmark::AddCustomContext("core_round_trip_ns", trip ? std::to_string(static_cast<long>(*trip)) : "n/a (one thread)");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
