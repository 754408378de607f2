hexflow_add_test(test_datasets
  test_catalog.cpp
  test_csg_parts.cpp
  test_model_tets.cpp
)
target_link_libraries(test_datasets PRIVATE hexflow::datasets hexflow_cli TBB::tbb)
