# capture_svc/lerobot_video: one camera's LeRobot v2.1 dataset video from a raw episode
# (resample onto the 1/fps grid, encode AV1/H.264 or remux H.264, check with libavformat).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LEROBOT_LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(Threads REQUIRED)

add_library(egomi_lerobot_video STATIC
  libav_util.cpp image_stats.cpp source_decoder.cpp dataset_encoder.cpp remux.cpp transcode.cpp
  dataset_video.cpp video_check.cpp)
target_include_directories(egomi_lerobot_video PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_lerobot_video PUBLIC PkgConfig::LEROBOT_LIBAV Threads::Threads)
egomi_warnings(egomi_lerobot_video)
