// egomi_sparks_svc: the online SPARKS keyframe memory (sparks_svc/README.md).
#include "sparks_svc/sparks_service.hpp"

int main(int argc, char** argv) {
  egomi::sparks::SparksService service;
  return egomi::dds::service_main(argc, argv, "sparks_svc",
                                  "EgoMI SPARKS keyframe memory: camera/head + state/ee -> sparks/keyframes",
                                  service);
}
