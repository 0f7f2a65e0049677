// egomi_policy_gateway: the π0 policy gateway service on the common main
// (policy_gateway_service.hpp).
#include "policy_gateway/policy_gateway_service.hpp"

int main(int argc, char** argv) {
  egomi::gateway::PolicyGatewayService service;
  return egomi::dds::service_main(argc, argv, "policy_gateway",
                                  "EgoMI policy gateway: remote π0 over openpi's websocket "
                                  "protocol, temporally ensembled targets at 25 Hz",
                                  service);
}
