hexflow_add_test(test_datasets
  test_catalog.cpp
)
target_link_libraries(test_datasets PRIVATE hexflow::datasets)
