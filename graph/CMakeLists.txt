# hexflow_graph: wires the kernels into the pipeline, owns timing and reporting.
add_library(hexflow_graph
  src/tet_input.cpp
  src/size_field.cpp
  src/default_size.cpp
  src/frames_stage.cpp
  src/pointset_stage.cpp
  src/pipeline.cpp
  src/recombine_stage.cpp
  src/check_stage.cpp
)
add_library(hexflow::graph ALIAS hexflow_graph)
target_include_directories(hexflow_graph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexflow_graph PUBLIC hexflow::kernels hexflow::engine PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
hexflow_set_warnings(hexflow_graph)
hexflow_fuzz_coverage(hexflow_graph)
