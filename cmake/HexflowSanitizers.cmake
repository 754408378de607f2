# Global sanitizer flags, from HEXFLOW_SANITIZE ("address;undefined" or "thread").
if(HEXFLOW_SANITIZE)
  string(REPLACE ";" "," _san "${HEXFLOW_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
  message(STATUS "hexflow: sanitizers ${_san}")
endif()
