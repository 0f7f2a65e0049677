# capture_svc/camera end to end: egomi_camera_svc as a process with a simulated head camera
# (and a V4L2 wrist camera without a device), frames on camera/head over DDS, the head pose
# from state/ee, health counters, clean stop.
egomi_add_test(NAME capture_camera_svc_test SOURCES camera_svc_test.cpp
  LIBS egomi_capture_camera egomi_math egomi_test_support LABEL integration TIMEOUT 120 LOCK dev_shm)
add_dependencies(capture_camera_svc_test egomi_camera_svc)
