hexflow_add_test(test_datasets
  test_catalog.cpp
  test_csg_parts.cpp
  test_model_tets.cpp
  test_surface_cleanup.cpp
)
target_link_libraries(test_datasets PRIVATE hexflow::datasets hexflow_cli TBB::tbb)
# The sliver cleanup is private to the generator (datasets/src/csg).
target_include_directories(test_datasets PRIVATE ${PROJECT_SOURCE_DIR}/datasets/src)
