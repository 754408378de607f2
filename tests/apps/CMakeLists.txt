hexflow_add_test(test_apps
  test_cli.cpp
  test_mesh_cli.cpp
  test_check_cli.cpp
  test_hostile_inputs.cpp
  test_tet_input.cpp
  test_default_size.cpp
)
target_link_libraries(test_apps PRIVATE hexflow_cli nlohmann_json::nlohmann_json)

# Spawn the real binary (signals and the environment are per process).
hexflow_add_test(test_interrupt test_interrupt.cpp test_huge_pages.cpp)
target_link_libraries(test_interrupt PRIVATE hexflow::engine hexflow::datasets hexflow_cli)
target_compile_definitions(test_interrupt PRIVATE HEXFLOW_BIN="$<TARGET_FILE:hexflow>")
add_dependencies(test_interrupt hexflow)

# The whole pipeline at 1, 2 and 8 threads on three models: the L-block in every pass, the
# cylinder and the engine block in the Release pass only (label models).
add_executable(test_determinism test_determinism.cpp)
target_link_libraries(test_determinism PRIVATE hexflow_test_support GTest::gtest_main hexflow_cli hexflow::datasets
  nlohmann_json::nlohmann_json)
hexflow_set_warnings(test_determinism)
hexflow_pch_reuse(test_determinism hexflow_test_support)
gtest_discover_tests(test_determinism TEST_FILTER "*/lblock" DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
gtest_discover_tests(test_determinism TEST_FILTER "*-*/lblock" DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900 LABELS models)

# hexflow-bench table2's plan and runs (the runner's sources; bench/ itself is optional).
set(_runners ${PROJECT_SOURCE_DIR}/bench/runners)
hexflow_add_test(test_bench_runners test_table2.cpp ${_runners}/paper_tables.cpp ${_runners}/pipeline_runs.cpp
                 ${_runners}/svg_plot.cpp ${_runners}/table2.cpp)
target_include_directories(test_bench_runners PRIVATE ${_runners})
target_link_libraries(test_bench_runners PRIVATE hexflow_cli hexflow::graph hexflow::datasets fmt::fmt TBB::tbb)
target_compile_definitions(test_bench_runners PRIVATE
  HEXFLOW_PAPER_TABLE2="${PROJECT_SOURCE_DIR}/bench/paper/table2.csv")
