# hexflow_kernels: the stage algorithms. Depends on hexflow_engine; TetGen is private to the adapter.
include(${CMAKE_CURRENT_SOURCE_DIR}/src/recombine/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/src/pointset/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/src/remesh/sources.cmake)
add_library(hexflow_kernels
  ${HEXFLOW_RECOMBINE_SOURCES}
  ${HEXFLOW_POINTSET_SOURCES}
  ${HEXFLOW_REMESH_SOURCES}
  src/tetgen/tetgen_adapter.cpp
  src/tetgen/tetgen_assert.cpp
  src/tetgen/tetgen_exactinit.cpp
  src/tetgen/tetrahedralize.cpp
  src/sparse/csr_assembly.cpp
  src/sparse/pcg.cpp
  src/sparse/connection_amg.cpp
  src/sparse/cgls.cpp
  src/sparse/cgmn.cpp
  src/frames/cube_rotations.cpp
  src/frames/sh_l4.cpp
  src/frames/boundary_frames.cpp
  src/frames/frame_field.cpp
  src/frames/singularities.cpp
  src/check/cell_corners.cpp
  src/check/face_matching.cpp
  src/check/mesh_check.cpp
  src/check/partition_check.cpp
  src/check/surface_distance.cpp
)
add_library(hexflow::kernels ALIAS hexflow_kernels)
target_include_directories(hexflow_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hexflow_kernels PUBLIC hexflow::engine PRIVATE TetGen::TetGen)
hexflow_set_warnings(hexflow_kernels)
hexflow_pch(hexflow_kernels <Eigen/Dense> <tbb/parallel_for.h> <tbb/parallel_reduce.h> <vector> <algorithm>)
# Replaces glibc's __assert_fail (see the file): it must not see glibc's declaration.
set_source_files_properties(src/tetgen/tetgen_assert.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
                            SKIP_UNITY_BUILD_INCLUSION ON)
# Replaces TetGen's exactinit (see the file): kept out of the unity build, which would put
# tetgen.h's declaration of it and the definition in one translation unit with other code.
set_source_files_properties(src/tetgen/tetgen_exactinit.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
