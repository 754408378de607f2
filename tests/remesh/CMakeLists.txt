hexflow_add_test(test_remesh
  remesh_test_support.cpp
  test_aabb_queries.cpp
  test_remesh_boundary.cpp
  test_constrained_delaunay.cpp
  test_refinement_distances.cpp
  test_slab_delaunay.cpp
  test_solid_classifier.cpp
)
target_link_libraries(test_remesh PRIVATE hexflow::kernels hexflow::datasets)
# The refinement trackers and the solid classifier are the kernel's detail: their tests read
# the private headers.
target_include_directories(test_remesh PRIVATE ${PROJECT_SOURCE_DIR}/kernels/src)

# The pipeline up to T' on whole models. The catalog models run in the Release and the
# ASan+UBSan passes (the CAD parts, label "models", take minutes under ASan); the shared datasets
# (label "datasets") only in scripts/test-models.sh (results in bench/RESULTS.md).
add_executable(test_remesh_models test_remesh_models.cpp)
target_link_libraries(test_remesh_models PRIVATE hexflow_test_support GTest::gtest_main hexflow::graph
  hexflow::datasets)
hexflow_set_warnings(test_remesh_models)
hexflow_pch_reuse(test_remesh_models hexflow_test_support)
set(_simple "*CatalogModels*/box:*CatalogModels*/lblock:*CatalogModels*/holed_box:*CatalogModels*/cylinder:*CatalogModels*/tube")
gtest_discover_tests(test_remesh_models TEST_FILTER "${_simple}" DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
gtest_discover_tests(test_remesh_models TEST_FILTER "*CatalogModels*-${_simple}" DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 900 LABELS models)
gtest_discover_tests(test_remesh_models TEST_FILTER "*SharedDatasets*" DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 1800 LABELS datasets)
