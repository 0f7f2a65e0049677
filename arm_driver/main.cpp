// egomi_arm_driver: the torso and both 7-DoF arms, one CAN bus per group
// (joints/{torso,arm_left,arm_right}/{state,command}). Wiring only: the behaviour is
// JointDriverService's (services/motors), motors and ids come from the config
// (deploy/config/arm_driver.yaml). A robot without a torso bus leaves `torso` out.
#include "services/motors/joint_driver_service.hpp"

int main(int argc, char** argv) {
  egomi::motors::JointDriverService service({"arm_left", "arm_right"}, {"torso"});
  return egomi::dds::service_main(argc, argv, "arm_driver",
                                  "Arm and torso driver: DM motors over CAN (SocketCAN or the userspace bus)",
                                  service);
}
