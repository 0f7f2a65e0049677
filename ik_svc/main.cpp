// egomi_ik_svc: whole-body inverse kinematics and the FK publisher (ik_svc/README.md).
#include "ik_svc/ik_service.hpp"

int main(int argc, char** argv) {
  egomi::ik::IkService service;
  return egomi::dds::service_main(argc, argv, "ik_svc",
                                  "EgoMI whole-body IK: target/ee -> joint commands; joints -> state/ee",
                                  service);
}
