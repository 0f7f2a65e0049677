# capture_svc/synth: the scripted operator of `./egomi synth` (pure), and the executable that
# records its episodes through the real recorder with the simulated cameras.
add_library(egomi_capture_synth STATIC operator_script.cpp)
target_include_directories(egomi_capture_synth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_capture_synth PUBLIC Eigen3::Eigen egomi_math)
egomi_warnings(egomi_capture_synth)

# Only with the parts it records through: the simulated cameras and the recorder.
if(TARGET egomi_capture_camera AND TARGET egomi_recorder)
  add_executable(egomi_synth synth_main.cpp)
  target_link_libraries(egomi_synth PRIVATE egomi_capture_synth egomi_capture_camera egomi_recorder egomi_core
    CLI11::CLI11)
  egomi_warnings(egomi_synth)
  install(TARGETS egomi_synth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
