# Fuzz targets: one per reader and one for the whole pipeline on tiny inputs.
# - Fuzz builds (HEXFLOW_FUZZ, Clang): test fuzz.<target> runs libFuzzer for HEXFLOW_FUZZ_SECONDS
#   from the seed corpus (corpus/<seeds>) plus the regressions; new inputs go to the build tree.
# - Every build: test fuzz_replay.<target> runs the target once on each seed and regression, so
#   a crash once found stays fixed in the Release and sanitizer passes as well.
add_library(hexflow_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(hexflow_fuzz_support PUBLIC hexflow::engine)
hexflow_set_warnings(hexflow_fuzz_support)
hexflow_fuzz_coverage(hexflow_fuzz_support)
if(NOT HEXFLOW_FUZZ)
  add_library(hexflow_fuzz_replay STATIC fuzz_replay_main.cpp)
  hexflow_set_warnings(hexflow_fuzz_replay)
endif()

set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(_regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)

# hexflow_add_fuzz_target(name seeds max_len [libraries...])
function(hexflow_add_fuzz_target name seeds max_len)
  set(exe fuzz_${name})
  add_executable(${exe} fuzz_${name}.cpp)
  target_link_libraries(${exe} PRIVATE hexflow_fuzz_support ${ARGN})
  hexflow_set_warnings(${exe})
  hexflow_fuzz_coverage(${exe})
  set(inputs ${_corpus}/${seeds})
  if(EXISTS ${_regressions}/${name})
    list(APPEND inputs ${_regressions}/${name})
  endif()
  if(HEXFLOW_FUZZ)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    file(MAKE_DIRECTORY ${_work}/${name} ${_work}/artifacts)
    add_test(NAME fuzz.${name}
      COMMAND ${exe} -max_total_time=${HEXFLOW_FUZZ_SECONDS} -max_len=${max_len} -timeout=60
              -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix=${_work}/artifacts/${name}-
              ${_work}/${name} ${inputs})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  else()
    target_link_libraries(${exe} PRIVATE hexflow_fuzz_replay)
    add_test(NAME fuzz_replay.${name} COMMAND ${exe} ${inputs})
    set_tests_properties(fuzz_replay.${name} PROPERTIES TIMEOUT 600)
  endif()
endfunction()

hexflow_add_fuzz_target(read_medit medit 16384)
hexflow_add_fuzz_target(read_tetgen tetgen 16384)
hexflow_add_fuzz_target(read_gmsh gmsh 16384)
hexflow_add_fuzz_target(read_vtu vtu 16384)
hexflow_add_fuzz_target(read_obj obj 16384)
hexflow_add_fuzz_target(read_off off 16384)
hexflow_add_fuzz_target(read_stl stl 16384)
hexflow_add_fuzz_target(mesh mesh 4096 hexflow::graph TBB::tbb)
