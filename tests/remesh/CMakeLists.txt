hexflow_add_test(test_remesh
  remesh_test_support.cpp
  test_aabb_queries.cpp
  test_remesh_boundary.cpp
  test_constrained_delaunay.cpp
)
target_link_libraries(test_remesh PRIVATE hexflow::kernels hexflow::datasets)

# The pipeline up to T' on whole models: minutes, not seconds. Labelled so that the test
# command runs the catalog in the Release pass only and the shared datasets not at all
# (scripts/test-models.sh runs both; results in bench/RESULTS.md).
# Not built under sanitizers, which never run it (it would only cost the test command build time).
if(NOT HEXFLOW_SANITIZE)
  add_executable(test_remesh_models test_remesh_models.cpp)
  target_link_libraries(test_remesh_models PRIVATE hexflow_test_support GTest::gtest_main hexflow::graph
    hexflow::datasets)
  hexflow_set_warnings(test_remesh_models)
  hexflow_pch_reuse(test_remesh_models hexflow_test_support)
  gtest_discover_tests(test_remesh_models TEST_FILTER "*CatalogModels*" DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 900 LABELS models)
  gtest_discover_tests(test_remesh_models TEST_FILTER "*SharedDatasets*" DISCOVERY_TIMEOUT 120
    PROPERTIES TIMEOUT 1800 LABELS datasets)
endif()
