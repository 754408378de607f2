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
  endif()
  message(STATUS "hexflow: sanitizers ${_san}")
endif()
