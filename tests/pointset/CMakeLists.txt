hexflow_add_test(test_pointset
  pointset_fixture.cpp
  test_pgp.cpp
  test_curl_correction.cpp
  test_spatial_hash.cpp
  test_extraction.cpp
  test_frame_lattice.cpp
  test_mesh_triangles.cpp
)
target_link_libraries(test_pointset PRIVATE hexflow::graph hexflow::datasets)
# (kernels/src: the spatial hash's test reads its private cell-table header.)
target_include_directories(test_pointset PRIVATE ${PROJECT_SOURCE_DIR}/kernels/src)
