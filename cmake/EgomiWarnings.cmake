# Compiler warnings for the project's own targets (not for generated IDL code).
function(egomi_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wnull-dereference -Wformat=2)
  if(EGOMI_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
