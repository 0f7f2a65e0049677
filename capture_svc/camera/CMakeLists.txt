# capture_svc/camera: camera sources behind one interface (V4L2, ZED 2i side-by-side split,
# simulated tabletop, video file), the per-camera grab thread, and egomi_camera_svc which
# publishes them on camera/* through zero-copy loans.
#
# OpenCV from Debian, found by hand: the narrow -dev packages (libopencv-core-dev,
# -imgproc-dev, -videoio-dev) ship no CMake package (only libopencv-dev, with every module,
# does). videoio pulls in imgcodecs and FFmpeg for mp4 files.
find_path(EGOMI_CAMERA_OPENCV_INCLUDE_DIR opencv2/videoio.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(EGOMI_CAMERA_OPENCV_CORE opencv_core REQUIRED)
find_library(EGOMI_CAMERA_OPENCV_IMGPROC opencv_imgproc REQUIRED)
find_library(EGOMI_CAMERA_OPENCV_VIDEOIO opencv_videoio REQUIRED)
add_library(egomi_camera_opencv INTERFACE)
target_include_directories(egomi_camera_opencv SYSTEM INTERFACE ${EGOMI_CAMERA_OPENCV_INCLUDE_DIR})
target_link_libraries(egomi_camera_opencv INTERFACE ${EGOMI_CAMERA_OPENCV_VIDEOIO}
  ${EGOMI_CAMERA_OPENCV_IMGPROC} ${EGOMI_CAMERA_OPENCV_CORE})

# The sources, the grabber and the configuration: no DDS.
add_library(egomi_capture_camera STATIC
  frame_pacer.cpp
  v4l2_camera.cpp
  zed_split.cpp
  tabletop_scene.cpp
  scene_renderer.cpp
  simulated_camera.cpp
  file_camera.cpp
  pixel_convert.cpp
  camera_grabber.cpp
  camera_config.cpp
  camera_factory.cpp)
target_include_directories(egomi_capture_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_capture_camera PUBLIC egomi_camera_opencv egomi_core egomi_config
  Eigen3::Eigen Threads::Threads)
target_compile_features(egomi_capture_camera PUBLIC cxx_std_20)
egomi_warnings(egomi_capture_camera)

# The service: state/ee poses for the simulated cameras, loaned image samples on camera/*.
add_library(egomi_capture_camera_service STATIC ee_pose_cache.cpp camera_service.cpp)
target_include_directories(egomi_capture_camera_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_capture_camera_service PUBLIC egomi_capture_camera egomi_dds egomi_math)
egomi_warnings(egomi_capture_camera_service)

add_executable(egomi_camera_svc main.cpp)
target_link_libraries(egomi_camera_svc PRIVATE egomi_capture_camera_service)
egomi_warnings(egomi_camera_svc)

install(TARGETS egomi_camera_svc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
