hexflow_add_test(test_remesh
  remesh_test_support.cpp
  test_aabb_queries.cpp
  test_remesh_boundary.cpp
  test_constrained_delaunay.cpp
)
target_link_libraries(test_remesh PRIVATE hexflow::kernels hexflow::datasets)
