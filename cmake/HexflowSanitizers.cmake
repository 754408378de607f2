# Global sanitizer flags, from HEXFLOW_SANITIZE ("address;undefined" or "thread").
if(HEXFLOW_SANITIZE)
  string(REPLACE ";" "," _san "${HEXFLOW_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
  if("undefined" IN_LIST HEXFLOW_SANITIZE)
    # oneTBB's flow graph tasks finalize themselves through a downcast after their destructor
    # ran (tbb/detail/_flow_graph_impl.h), which the vptr check reports although the memory is
    # still the pool's and never read as the object; every other UB check stays on.
    add_compile_options(-fno-sanitize=vptr)
    add_link_options(-fno-sanitize=vptr)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_LIST_DIR}/sanitizer-ignorelist.txt)
    endif()
  endif()
  message(STATUS "hexflow: sanitizers ${_san}")
endif()

# libFuzzer: the driver links into the fuzz targets only (tests/fuzz); coverage instrumentation
# (fuzzer-no-link) goes where the fuzzed code is: the engine (readers, mesh checks) and the graph
# (input validation, stage wiring). Not the kernels: their comparison tracing would make the rest
# of the suite, built in the same tree, ~2.5x slower.
if(HEXFLOW_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HEXFLOW_FUZZ needs Clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-16")
endif()
function(hexflow_fuzz_coverage target)
  if(HEXFLOW_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
