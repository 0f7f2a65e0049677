# Benchmarks: each prints a table and writes JSON (./egomi bench NAME); ctest runs each one
# briefly (--quick) so that none can rot.
add_library(egomi_bench_support STATIC bench_report.cpp)
target_include_directories(egomi_bench_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_bench_support PUBLIC nlohmann_json::nlohmann_json)
egomi_warnings(egomi_bench_support)

# egomi_add_bench(NAME dashed-name SOURCES ... LIBS ... [LOCK lock])
function(egomi_add_bench)
  cmake_parse_arguments(B "" "NAME;LOCK" "SOURCES;LIBS" ${ARGN})
  string(REPLACE "-" "_" exe_suffix ${B_NAME})
  set(exe egomi_bench_${exe_suffix})
  add_executable(${exe} ${B_SOURCES})
  target_link_libraries(${exe} PRIVATE egomi_bench_support ${B_LIBS})
  egomi_warnings(${exe})
  add_test(NAME bench_smoke.${B_NAME}
    COMMAND ${exe} --quick --json ${CMAKE_BINARY_DIR}/bench/smoke/${B_NAME}.json)
  set_tests_properties(bench_smoke.${B_NAME} PROPERTIES LABELS bench TIMEOUT 300)
  if(B_LOCK)
    set_tests_properties(bench_smoke.${B_NAME} PROPERTIES RESOURCE_LOCK ${B_LOCK})
  endif()
endfunction()

egomi_add_bench(NAME dds-image SOURCES dds_image_bench.cpp
  LIBS egomi_test_support CLI11::CLI11 LOCK dev_shm)

# Components' own bench tests, one folder each.
file(GLOB component_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${component_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
