# capture_svc: cameras (camera/), the WebXR pose stream and drive-by-wire (vr/), the episode
# recorder (recorder/); each part in its own folder with its own CMakeLists.txt.
foreach(part camera vr recorder synth)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
