# capture_svc/synth: the scripted operator of `./egomi synth` (pure), and the executable that
# records its episodes through the real recorder with the simulated cameras.
add_library(egomi_capture_synth STATIC operator_script.cpp)
target_include_directories(egomi_capture_synth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_capture_synth PUBLIC Eigen3::Eigen)
egomi_warnings(egomi_capture_synth)
