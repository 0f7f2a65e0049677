// egomi_vr_svc: the WebXR pose stream (vr/frame) and drive-by-wire (gripper/*/command) of
// capture_svc on the common main (vr_service.hpp, README.md).
#include "capture_svc/vr/vr_service.hpp"

int main(int argc, char** argv) {
  egomi::capture::VrService service;
  return egomi::dds::service_main(argc, argv, "capture_vr",
                                  "EgoMI VR capture: serves the WebXR page, publishes vr/frame and "
                                  "drives the grippers from the triggers",
                                  service);
}
