hexflow_add_test(test_kernels
  test_tetrahedralize.cpp
)
target_link_libraries(test_kernels PRIVATE hexflow::kernels hexflow::datasets)
