# hexflow_datasets: model generators and the catalog. Depends on engine (and later the TetGen
# adapter and OpenVDB, privately).
add_library(hexflow_datasets
  src/structured_grid.cpp
  src/orthogonal_solid.cpp
  src/catalog.cpp
  src/primitives.cpp
)
add_library(hexflow::datasets ALIAS hexflow_datasets)
target_include_directories(hexflow_datasets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexflow_datasets PUBLIC hexflow::engine)
hexflow_set_warnings(hexflow_datasets)
