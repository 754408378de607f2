# hexflow_engine: mesh data, file formats, geometry, numerics types. Depends on TBB and Eigen only.
add_library(hexflow_engine
  src/index.cpp
  src/errors.cpp
  src/progress.cpp
  src/interrupt.cpp
  src/resources.cpp
  src/geometry.cpp
  src/tet_mesh.cpp
  src/tet_adjacency.cpp
  src/surface_mesh.cpp
  src/surface_flips.cpp
  src/surface_split.cpp
  src/surface_shells.cpp
  src/cell_tables.cpp
  src/hexdom_mesh.cpp
  src/hexdom_boundary.cpp
  src/mesh_edges.cpp
  src/spatial_order.cpp
  src/uncached_fill.cpp
  src/surface_samples.cpp
  src/aabb_tree.cpp
  src/aabb_queries.cpp
  src/self_intersection.cpp
  src/io/atomic_file.cpp
  src/io/format.cpp
  src/io/medit.cpp
  src/io/tetgen_files.cpp
  src/io/gmsh.cpp
  src/io/vtu.cpp
  src/io/obj.cpp
  src/io/off.cpp
  src/io/stl.cpp
)
add_library(hexflow::engine ALIAS hexflow_engine)
target_include_directories(hexflow_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hexflow_engine PUBLIC TBB::tbb Eigen3::Eigen PRIVATE fmt::fmt)
hexflow_set_warnings(hexflow_engine)
hexflow_fuzz_coverage(hexflow_engine)
hexflow_pch(hexflow_engine <Eigen/Core> <Eigen/Geometry> <tbb/parallel_for.h> <fmt/format.h> <vector> <string>
            <algorithm> <filesystem>)
