# capture_svc/recorder: the raw episode recorder. egomi_recorder is the in-process library
# (no DDS: the service, the scripted operator, tests and benchmarks record through it);
# egomi_recorder_svc the DDS service; egomi_record its command line.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)

add_library(egomi_recorder STATIC
  sys_io.cpp file_writer.cpp stream_rows.cpp stream_writer.cpp video_encoder.cpp video_probe.cpp
  camera_recorder.cpp episode_meta.cpp episode_files.cpp episode.cpp episode_recorder.cpp
  episode_check.cpp)
target_include_directories(egomi_recorder PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_recorder PUBLIC egomi_core nlohmann_json::nlohmann_json PRIVATE PkgConfig::LIBAV)
target_compile_definitions(egomi_recorder PRIVATE EGOMI_SOFTWARE_VERSION="${PROJECT_VERSION}")
egomi_warnings(egomi_recorder)

# Start/stop control: the button edge, the control socket, the request handling.
add_library(egomi_recorder_control STATIC button_edge.cpp control_socket.cpp recording_control.cpp)
target_include_directories(egomi_recorder_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_recorder_control PUBLIC egomi_recorder)
egomi_warnings(egomi_recorder_control)

add_executable(egomi_recorder_svc recorder_main.cpp)
target_link_libraries(egomi_recorder_svc PRIVATE egomi_recorder_control egomi_dds)
egomi_warnings(egomi_recorder_svc)

add_executable(egomi_record record_cli.cpp)
target_link_libraries(egomi_record PRIVATE egomi_recorder_control CLI11::CLI11)
egomi_warnings(egomi_record)

install(TARGETS egomi_recorder_svc egomi_record RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
