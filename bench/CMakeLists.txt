# Benchmarks: Google Benchmark micro-benchmarks per kernel, and runners for whole-stage runs.

# The machine context of a scaling number: the core-to-core round trip.
add_library(hexflow_bench_probe STATIC probe/core_round_trip.cpp)
target_include_directories(hexflow_bench_probe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/probe)
target_link_libraries(hexflow_bench_probe PUBLIC TBB::tbb)
hexflow_set_warnings(hexflow_bench_probe)

# The micro-benchmarks' main: Google Benchmark's, after hexflow's huge-page re-exec.
add_library(hexflow_bm_main STATIC micro/bm_main.cpp)
target_link_libraries(hexflow_bm_main PUBLIC benchmark::benchmark PRIVATE hexflow_huge_pages hexflow_bench_probe)
hexflow_set_warnings(hexflow_bm_main)
add_executable(bm_mesh_core micro/bm_mesh_core.cpp)
target_link_libraries(bm_mesh_core PRIVATE hexflow::datasets hexflow::engine hexflow_bm_main)
hexflow_set_warnings(bm_mesh_core)

add_executable(hexflow-bench-core runners/core_memory.cpp)
target_link_libraries(hexflow-bench-core PRIVATE hexflow::datasets hexflow::engine fmt::fmt)
hexflow_set_warnings(hexflow-bench-core)

add_executable(bm_frame_field micro/bm_frame_field.cpp)
target_link_libraries(bm_frame_field PRIVATE hexflow::kernels hexflow::datasets hexflow_bm_main)
hexflow_set_warnings(bm_frame_field)

add_executable(bm_remesh micro/bm_remesh.cpp)
target_link_libraries(bm_remesh PRIVATE hexflow::kernels hexflow::datasets hexflow_bm_main)
target_include_directories(bm_remesh PRIVATE ${PROJECT_SOURCE_DIR}/kernels/src)  # the slab Delaunay (detail)
hexflow_set_warnings(bm_remesh)

add_executable(bm_datasets micro/bm_datasets.cpp)
target_link_libraries(bm_datasets PRIVATE hexflow::datasets hexflow_bm_main TBB::tbb)
hexflow_set_warnings(bm_datasets)

add_executable(bm_pointset micro/bm_pointset.cpp)
target_link_libraries(bm_pointset PRIVATE hexflow::graph hexflow::datasets hexflow_bm_main)
hexflow_set_warnings(bm_pointset)

# A large T' stand-in for the recombination (TetGen's Delaunay of a jittered lattice).
add_executable(hexflow-bench-jittered runners/jittered_delaunay.cpp)
target_link_libraries(hexflow-bench-jittered PRIVATE hexflow::engine TetGen::TetGen fmt::fmt)
hexflow_set_warnings(hexflow-bench-jittered)

add_executable(bm_recombine micro/bm_recombine.cpp)
target_link_libraries(bm_recombine PRIVATE hexflow::kernels hexflow::datasets hexflow_bm_main)
hexflow_set_warnings(bm_recombine)

# hexflow-bench: the pipeline by thread count, and the paper's Tables I and II beside ours.
add_executable(hexflow-bench runners/hexflow_bench.cpp runners/paper_tables.cpp runners/pipeline_runs.cpp
                             runners/svg_plot.cpp runners/table2.cpp)
target_link_libraries(hexflow-bench PRIVATE hexflow_cli hexflow::graph hexflow::datasets hexflow_bench_probe fmt::fmt CLI11::CLI11 TBB::tbb)
target_compile_definitions(hexflow-bench PRIVATE
  HEXFLOW_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets"
  HEXFLOW_PAPER_TABLE1="${CMAKE_CURRENT_SOURCE_DIR}/paper/table1.csv"
  HEXFLOW_PAPER_TABLE2="${CMAKE_CURRENT_SOURCE_DIR}/paper/table2.csv")
hexflow_set_warnings(hexflow-bench)
