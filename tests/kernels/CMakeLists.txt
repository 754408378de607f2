hexflow_add_test(test_kernels
  test_tetrahedralize.cpp
  test_sparse.cpp
  test_connection_amg.cpp
  test_cgls.cpp
  test_cgmn.cpp
  test_frames_math.cpp
  test_frame_field.cpp
)
target_link_libraries(test_kernels PRIVATE hexflow::kernels hexflow::datasets)
