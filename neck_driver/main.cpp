// egomi_neck_driver: the YAM neck, six DM motors on one CAN bus (joints/neck/{state,command}),
// and optionally the YAM's gripper motor as its own group on the same bus
// (joints/neck_gripper/{state,command}). Wiring only: the behaviour is JointDriverService's
// (services/motors), the motors and ids come from the config (deploy/config/neck_driver.yaml).
#include "services/motors/joint_driver_service.hpp"

int main(int argc, char** argv) {
  egomi::motors::JointDriverService service({"neck"}, {"neck_gripper"});
  return egomi::dds::service_main(argc, argv, "neck_driver",
                                  "YAM neck driver: DM motors over CAN (SocketCAN or the userspace bus)",
                                  service);
}
