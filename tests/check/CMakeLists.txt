hexflow_add_test(test_check
  test_mesh_check.cpp
  test_check_rules.cpp
  test_partition_check.cpp
  mixed_grid.cpp
)
target_link_libraries(test_check PRIVATE hexflow::kernels)
