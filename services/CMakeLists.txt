# The shared service framework: math, configuration, logging, DDS node, health.
add_subdirectory(math)
add_subdirectory(config)
add_subdirectory(core)
add_subdirectory(dds)
add_subdirectory(tools)
# CAN transports (can/), Damiao motor protocol and simulator (dm/), the motor chain runtime
# the joint drivers share (motors/), the Parquet writer and reader of the datasets (parquet/).
foreach(dir can dm motors parquet)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
