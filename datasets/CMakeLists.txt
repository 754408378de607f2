# hexflow_datasets: model generators and the catalog. Depends on engine and the TetGen adapter of
# kernels (tet meshes of catalog models); OpenVDB (CSG parts) is a PRIVATE dependency.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

# STATIC explicitly: FindOpenVDB sets BUILD_SHARED_LIBS ON in this directory.
add_library(hexflow_datasets STATIC
  src/structured_grid.cpp
  src/orthogonal_solid.cpp
  src/catalog.cpp
  src/primitives.cpp
  src/model_tets.cpp
  src/csg/sdf.cpp
  src/csg/parts.cpp
  src/csg/level_set_surface.cpp
  src/csg/surface_cleanup.cpp
)
add_library(hexflow::datasets ALIAS hexflow_datasets)
target_include_directories(hexflow_datasets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hexflow_datasets PUBLIC hexflow::engine PRIVATE hexflow::kernels OpenVDB::openvdb TBB::tbb)
hexflow_set_warnings(hexflow_datasets)
