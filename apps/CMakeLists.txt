# Command-line programs. The CLI is a library so that tests can drive it in-process.

# The huge-page re-exec of main(), shared with the benchmarks so that they measure the kernels in
# the memory regime of the pipeline.
add_library(hexflow_huge_pages STATIC hexflow/huge_pages.cpp)
target_include_directories(hexflow_huge_pages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
hexflow_set_warnings(hexflow_huge_pages)

add_library(hexflow_cli STATIC
  hexflow/cli.cpp
  hexflow/cmd_info.cpp
  hexflow/cmd_convert.cpp
  hexflow/cmd_tetrahedralize.cpp
  hexflow/cmd_gen.cpp
  hexflow/cmd_frames.cpp
  hexflow/cmd_points.cpp
  hexflow/cmd_mesh.cpp
  hexflow/progress.cpp
  hexflow/reports.cpp
  hexflow/cmd_recombine.cpp
  hexflow/cmd_check.cpp
)
target_include_directories(hexflow_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexflow_cli PUBLIC hexflow_huge_pages hexflow::graph hexflow::datasets hexflow::engine CLI11::CLI11
                                         fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(hexflow_cli PRIVATE HEXFLOW_VERSION="${PROJECT_VERSION}")
hexflow_set_warnings(hexflow_cli)

add_executable(hexflow hexflow/main.cpp)
target_link_libraries(hexflow PRIVATE hexflow_cli)
hexflow_set_warnings(hexflow)
