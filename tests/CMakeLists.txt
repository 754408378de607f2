# GoogleTest suite; one executable per layer, each test case registered with ctest.
include(GoogleTest)

add_library(hexflow_test_support STATIC support/temp_dir.cpp support/datasets_dir.cpp)
target_include_directories(hexflow_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexflow_test_support PUBLIC hexflow::engine GTest::gtest)
target_compile_definitions(hexflow_test_support PRIVATE
  HEXFLOW_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets")

function(hexflow_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hexflow_test_support GTest::gtest_main)
  hexflow_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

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
