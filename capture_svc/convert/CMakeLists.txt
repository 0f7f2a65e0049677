# capture_svc/convert: the conversion pipeline, raw episodes -> validated LeRobot v2.1
# dataset (docs/convert.md). egomi_convert_lib is the library (reading, validation,
# transforms, staging, publish, merge, report); egomi_convert and egomi_dataset the command
# lines.
if(NOT "sparks_svc" IN_LIST EGOMI_COMPONENTS)
  message(STATUS "capture_svc/convert needs sparks_svc (the keyframe column): not built")
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(CONVERT_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)

add_library(egomi_convert_lib STATIC
  csv_reader.cpp raw_episode.cpp rejection.cpp convert_settings.cpp pose_track.cpp video_index.cpp
  episode_plan.cpp dataset_layout.cpp feature_stats.cpp file_util.cpp episode_converter.cpp
  dataset_publish.cpp dataset_merge.cpp dataset_check.cpp progress.cpp conversion_report.cpp convert_run.cpp)
target_include_directories(egomi_convert_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_convert_lib PUBLIC egomi_math egomi_config egomi_parquet egomi_lerobot_video
  egomi_sparks egomi_sparks_online
  nlohmann_json::nlohmann_json PRIVATE PkgConfig::CONVERT_LIBAV Threads::Threads)
egomi_warnings(egomi_convert_lib)

add_executable(egomi_convert convert_main.cpp)
target_link_libraries(egomi_convert PRIVATE egomi_convert_lib CLI11::CLI11 PkgConfig::CONVERT_LIBAV)
egomi_warnings(egomi_convert)

add_executable(egomi_dataset dataset_main.cpp)
target_link_libraries(egomi_dataset PRIVATE egomi_convert_lib CLI11::CLI11)
egomi_warnings(egomi_dataset)

install(TARGETS egomi_convert egomi_dataset RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
