# capture_svc/vr integration tests: the server in-process against a Beast client (HTTP,
# HTTPS with the self-signed certificate, the websocket protocol and its faults), and
# egomi_vr_svc as a process driven by the real page in headless Debian chromium with a
# stand-in navigator.xr, checked on DDS (vr/frame, gripper/left/command).
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)
egomi_add_test(NAME capture_vr_server_test SOURCES vr_server_test.cpp
  LIBS egomi_vr_server LABEL integration TIMEOUT 60)
set_source_files_properties(vr_server_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

egomi_add_test(NAME capture_vr_browser_test SOURCES vr_browser_test.cpp
  LIBS egomi_vr_protocol egomi_test_support LABEL integration TIMEOUT 180 LOCK dev_shm)
target_compile_definitions(capture_vr_browser_test PRIVATE
  EGOMI_VR_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(capture_vr_browser_test egomi_vr_svc)
