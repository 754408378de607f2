hexflow_add_test(test_check
  test_mesh_check.cpp
  test_check_rules.cpp
  test_partition_check.cpp
  test_surface_distance.cpp
  mixed_grid.cpp
)
target_link_libraries(test_check PRIVATE hexflow::kernels)
