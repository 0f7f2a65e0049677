# Generates C++ from IDL with fastddsgen at build time into the build tree; nothing
# generated is committed. Users include "egomi_msgs/<Name>.h" and
# "egomi_msgs/<Name>PubSubTypes.h".
option(EGOMI_ROS2_TYPES "Generate ROS 2 compatible type names (fastddsgen -typeros2)" OFF)

# egomi_idl_library(NAME target IDLS a.idl b.idl ...)
function(egomi_idl_library)
  cmake_parse_arguments(I "" "NAME" "IDLS" ${ARGN})
  set(out_root ${CMAKE_BINARY_DIR}/generated)
  set(out_dir ${out_root}/${I_NAME})
  file(MAKE_DIRECTORY ${out_dir})
  set(flags -replace -cs -d ${out_dir} -I ${CMAKE_CURRENT_SOURCE_DIR})
  if(EGOMI_ROS2_TYPES)
    list(APPEND flags -typeros2)
  endif()
  set(all_idls)
  foreach(idl ${I_IDLS})
    list(APPEND all_idls ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
  endforeach()
  set(sources)
  foreach(idl ${I_IDLS})
    get_filename_component(stem ${idl} NAME_WE)
    set(outs ${out_dir}/${stem}.h ${out_dir}/${stem}.cxx
             ${out_dir}/${stem}PubSubTypes.h ${out_dir}/${stem}PubSubTypes.cxx)
    # Each run gets its own temporary directory: parallel runs sharing the default one
    # read each other's half-written preprocessor output.
    set(tmp_dir ${CMAKE_BINARY_DIR}/generated/tmp/${stem})
    # fastddsgen exits 0 even on a parse error, so the outputs are removed first and
    # checked afterwards: a broken IDL fails the build.
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${CMAKE_COMMAND} -E rm -f ${outs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${tmp_dir}
      COMMAND ${FASTDDSGEN} ${flags} -t ${tmp_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
      COMMAND ${CMAKE_COMMAND} "-DFILES=${outs}" -P ${PROJECT_SOURCE_DIR}/cmake/check_files_exist.cmake
      DEPENDS ${all_idls}
      COMMENT "fastddsgen ${idl}"
      VERBATIM)
    list(APPEND sources ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.cxx)
  endforeach()
  add_library(${I_NAME} STATIC ${sources})
  target_include_directories(${I_NAME} SYSTEM PUBLIC ${out_root} ${out_dir})
  target_link_libraries(${I_NAME} PUBLIC fastcdr fastrtps)
  set_target_properties(${I_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
