# Precompiled third-party headers: Eigen, oneTBB and GoogleTest cost 2-6 s of parsing in every
# translation unit that includes them. On by default with Clang only (the sanitizer builds): with
# GCC 12 the standard headers lose their system-header status through a PCH, and its
# -Warray-bounds / -Wstringop-overflow false positives inside std::string (GCC PR 105651) then
# break -Werror.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(_hexflow_pch_default ON)
else()
  set(_hexflow_pch_default OFF)
endif()
option(HEXFLOW_PCH "Precompile the heavy third-party headers" ${_hexflow_pch_default})

# hexflow_pch(target header...): precompile these headers for target (each becomes a forced
# first include of every source of target).
function(hexflow_pch target)
  if(HEXFLOW_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# hexflow_pch_reuse(target from): compile target with the precompiled headers of from (same
# flags needed: the test executables share the test-support library's).
function(hexflow_pch_reuse target from)
  if(HEXFLOW_PCH)
    target_precompile_headers(${target} REUSE_FROM ${from})
  endif()
endfunction()
