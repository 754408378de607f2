hexflow_add_test(test_engine
  test_bits.cpp
  test_geometry.cpp
  test_tet_adjacency.cpp
  test_mesh_edges.cpp
  test_boundary.cpp
  test_cell_tables.cpp
  test_self_intersection.cpp
  test_aabb_tree.cpp
  test_surface_flips.cpp
  test_surface_shells.cpp
  test_io_roundtrip.cpp
  test_io_errors.cpp
  test_medit_parallel.cpp
  test_spatial_order.cpp
  test_io_conventions.cpp
)
target_link_libraries(test_engine PRIVATE hexflow::datasets)
