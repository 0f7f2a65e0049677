// egomi_camera_svc: the cameras of capture_svc on camera/head, camera/wrist_left and
// camera/wrist_right (V4L2, ZED 2i side-by-side, simulated tabletop, video file).
// Wiring only; the behaviour is CameraService's (camera_service.hpp).
#include "capture_svc/camera/camera_service.hpp"

int main(int argc, char** argv) {
  egomi::camera::CameraService service;
  return egomi::dds::service_main(argc, argv, "camera_svc",
                                  "capture_svc cameras: V4L2, ZED 2i, simulated and file sources on camera/*",
                                  service);
}
