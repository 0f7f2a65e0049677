# Unit tests, DDS loopback integration tests and benchmarks. Every folder below unit/, and
# every component folder below integration/ and bench/, that has a CMakeLists.txt is added.
add_subdirectory(support)
add_subdirectory(qemu)  # first: defines egomi_add_guest_test() for the folders below
file(GLOB unit_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir ${unit_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(integration)
add_subdirectory(bench)
