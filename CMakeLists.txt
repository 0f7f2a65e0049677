# EgoMI stack: top-level build. Layout and conventions: docs/architecture.md.
cmake_minimum_required(VERSION 3.22)
project(egomi VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Build-tree layout mirrors the install layout (bin/, share/egomi/), so executables find
# their data relative to themselves in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(EGOMI_SHARE_DIR ${CMAKE_BINARY_DIR}/share/egomi)

option(EGOMI_BUILD_TESTS "Build unit, integration tests and benchmarks" ON)

include(GNUInstallDirs)
include(cmake/EgomiDependencies.cmake)
include(cmake/EgomiWarnings.cmake)
include(cmake/EgomiIdl.cmake)

add_subdirectory(idl)
add_subdirectory(services)

# Components, each in its own folder with its own CMakeLists.txt (find_package of its own
# dependencies, its libraries and executables). Added as they come into existence.
set(EGOMI_COMPONENTS capture_svc sparks_svc policy_gateway ik_svc arm_driver neck_driver
    gripper_driver)
foreach(component ${EGOMI_COMPONENTS})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

add_subdirectory(deploy)

# egomi_runtime: every executable of the stack (not the tests and benchmarks), what
# `./egomi demo` and `./egomi up` build, so that a first demo does not wait for the tests.
function(egomi_collect_executables dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(found "")
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      list(APPEND found ${t})
    endif()
  endforeach()
  foreach(sub ${subdirs})
    egomi_collect_executables(${sub} sub_found)
    list(APPEND found ${sub_found})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
egomi_collect_executables(${PROJECT_SOURCE_DIR} EGOMI_RUNTIME_EXECUTABLES)
add_custom_target(egomi_runtime)
add_dependencies(egomi_runtime ${EGOMI_RUNTIME_EXECUTABLES})

if(EGOMI_BUILD_TESTS)
  enable_testing()
  include(cmake/EgomiTesting.cmake)
  add_subdirectory(tests)
endif()

install(PROGRAMS egomi DESTINATION ${CMAKE_INSTALL_BINDIR})
