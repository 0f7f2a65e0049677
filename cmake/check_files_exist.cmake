# cmake -DFILES="a;b" -P check_files_exist.cmake: fails when any listed file is missing.
foreach(f ${FILES})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "expected generated file is missing: ${f} (see the generator's output above)")
  endif()
endforeach()
