# hexflow_set_warnings(target): the project's warning set, applied per target.
function(hexflow_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor
                                           -Wconversion -Wno-sign-conversion
                                           -Wno-restrict)  # GCC 12 false positives in std::string
  if(HEXFLOW_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
