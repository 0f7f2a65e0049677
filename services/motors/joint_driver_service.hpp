// The service both joint drivers run (neck_driver, arm_driver): one MotorChain per joint
// group, each on its own bus, wired to DDS:
//   joints/{group}/command (JointCommand, reliable) -> the chain's targets
//   the chain's readings   -> joints/{group}/state (JointState, best effort, every cycle)
//   system/estop (EStop, latched) -> damping on every chain while engaged, and when the e-stop
//                                    publisher that was there disappears (estop_on_publisher_loss)
//   system/reset (DriverReset)    -> the explicit way out of a chain's error state
//   health: the worst lifecycle of the chains, their messages, a loop per chain, counters by
//   reason ("neck/lost_reply"). A chain on its way home is INACTIVE ("homing neck: 0.42 rad
//   to go"), so the service is ACTIVE only once every chain is at home and takes commands.
//
// Configuration (docs/motor_drivers.md): `chains:` maps group names to chain sections
// (services/motors/chain_config.hpp); which names a driver accepts and needs is the driver's.
#pragma once

#include <string>
#include <vector>

#include "services/dds/service_main.hpp"
#include "services/motors/chain_config.hpp"

namespace egomi::motors {

class JointDriverService final : public dds::Service {
 public:
  // Every group in `required` must be configured; those in `optional` may be.
  JointDriverService(std::vector<std::string> required, std::vector<std::string> optional);

  void configure(const config::Section& section) override;
  int run(dds::Node& node, ShutdownSignal& shutdown) override;

 private:
  std::vector<std::string> required_;
  std::vector<std::string> optional_;
  std::vector<ChainConfig> chains_;
  bool estop_on_publisher_loss_ = true;
};

}  // namespace egomi::motors
