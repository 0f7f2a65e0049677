# capture_svc/camera: the camera sources (simulated tabletop, ZED split, file playback, V4L2
# open errors and a skipped live test without /dev/video*), the grab thread (stamps,
# reconnect, exceptions), the frame pacer on a stepped clock, the configuration, and the image
# message fill and pose cache.
egomi_add_test(NAME capture_camera_sources_test
  SOURCES simulated_camera_test.cpp zed_split_test.cpp file_camera_test.cpp v4l2_camera_test.cpp
    camera_grabber_test.cpp camera_config_test.cpp frame_pacer_test.cpp
  LIBS egomi_capture_camera LABEL unit TIMEOUT 120)
egomi_add_test(NAME capture_camera_service_test SOURCES image_message_test.cpp ee_pose_cache_test.cpp
  LIBS egomi_capture_camera_service LABEL unit)
