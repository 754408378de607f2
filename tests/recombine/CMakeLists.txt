hexflow_add_test(test_recombine
  grid_generator.cpp
  test_templates.cpp
  test_matching.cpp
  test_selection.cpp
  test_recombine_cli.cpp
)
target_link_libraries(test_recombine PRIVATE hexflow::kernels hexflow::datasets hexflow_cli nlohmann_json::nlohmann_json)
# The selection's cell shapes are the kernel's detail: their test reads the private header.
target_include_directories(test_recombine PRIVATE ${PROJECT_SOURCE_DIR}/kernels/src)
