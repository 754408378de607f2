# GoogleTest suite; one executable per layer, each test case registered with ctest.
include(GoogleTest)

add_library(hexflow_test_support STATIC support/temp_dir.cpp support/datasets_dir.cpp)
target_include_directories(hexflow_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexflow_test_support PUBLIC hexflow::engine GTest::gtest)
# On the one source that needs it: the test executables reuse this target's precompiled
# headers, which need the same flags.
set_source_files_properties(support/datasets_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS HEXFLOW_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets")
hexflow_set_warnings(hexflow_test_support)
hexflow_pch(hexflow_test_support <gtest/gtest.h> <Eigen/Dense> <tbb/global_control.h> <vector> <string>
            <algorithm> <cmath> <random> <filesystem>)

function(hexflow_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hexflow_test_support GTest::gtest_main)
  hexflow_set_warnings(${name})
  hexflow_pch_reuse(${name} hexflow_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

if(HEXFLOW_SANITIZE STREQUAL "thread")
  add_subdirectory(tsan)
  return()
endif()

add_subdirectory(engine)
add_subdirectory(kernels)
add_subdirectory(datasets)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/recombine/CMakeLists.txt)
  add_subdirectory(recombine)
endif()
foreach(_stage pointset remesh)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_stage}/CMakeLists.txt)
    add_subdirectory(${_stage})
  endif()
endforeach()
add_subdirectory(check)
add_subdirectory(apps)
add_subdirectory(fuzz)
