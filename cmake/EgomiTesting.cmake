# Helpers to declare tests. Every test binary is a GoogleTest program; its cases are
# discovered into ctest one by one so that failures name the case.
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# egomi_add_test(NAME n SOURCES s... LIBS l... [LABEL unit|integration|bench] [TIMEOUT s]
#                [LOCK name] [SERIAL])
# One label per test: gtest discovery cannot carry a list-valued property.
# LOCK serialises tests that share a host resource (tests using DDS lock "dev_shm", as they
# account for what they leave in /dev/shm). SERIAL runs the test alone (RUN_SERIAL).
function(egomi_add_test)
  cmake_parse_arguments(T "SERIAL" "NAME;TIMEOUT;LOCK;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  egomi_warnings(${T_NAME})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  set(props LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT})
  if(T_LOCK)
    list(APPEND props RESOURCE_LOCK ${T_LOCK})
  endif()
  if(T_SERIAL)  # heavy: nothing else runs beside it (the whole simulated robot, say)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  # Typed tests keep gtest's index names (no custom name generator): CMake's discovery only
  # recognises "Suite/N" and prints the type instead.
  gtest_discover_tests(${T_NAME} PROPERTIES ${props} DISCOVERY_TIMEOUT 60)
endfunction()
