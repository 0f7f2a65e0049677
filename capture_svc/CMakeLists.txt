# capture_svc: cameras (camera/), the WebXR pose stream and drive-by-wire (vr/), the episode
# recorder (recorder/), the scripted operator (synth/), LeRobot dataset videos (lerobot_video/) and
# the conversion pipeline (convert/); each part in its own folder with its own CMakeLists.txt.
foreach(part camera vr recorder synth lerobot_video convert)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
