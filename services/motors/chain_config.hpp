// Configuration of one motor chain (one CAN bus, one joint group): the bus, the loop, the
// safety times, homing, and per joint the motor's ids, model, limits, gains, home and how
// motor angles map to joint angles. Read from a service's config section (read_chain_config)
// with every value checked at start-up; see docs/motor_drivers.md for the file format and
// defaults.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "services/config/section.hpp"
#include "services/dm/dm_protocol.hpp"

namespace egomi::motors {

inline constexpr std::size_t kMaxMotorsPerChain = 8;  // egomi::msg::kMaxJointsPerGroup

struct MotorConfig {
  std::string joint;                 // joint name, for logs and health
  uint32_t id = 0;                   // the motor's CAN id (ESC_ID); MIT commands go to id + 0x000
  uint32_t master_id = 0;            // where its feedback arrives (MST_ID), default id + 0x10
  can::dm::MotorModel model = can::dm::MotorModel::kDM4310;
  double min_rad = 0.0;              // joint limits (joint frame)
  double max_rad = 0.0;
  double kp_Nm_per_rad = 0.0;        // position gain used when a command carries no gains
  double kd_Nm_s_per_rad = 0.0;
  double damping_kd_Nm_s_per_rad = 1.0;   // kd of the damping mode (kp = 0)
  double max_velocity_rad_s = 1.0;        // interpolation limits
  double max_acceleration_rad_s2 = 10.0;
  double max_torque_Nm = 0.0;        // feed-forward torque clamp (0: none allowed)
  double direction = 1.0;            // joint = direction * motor + offset
  double offset_rad = 0.0;
  std::optional<double> home_rad;    // where the chain homes after enable (joint frame, in limits)
};

struct ChainConfig {
  std::string group;                 // joint group ("neck", "arm_left", ...)
  std::string bus_url;               // services/can/bus_url.hpp
  double rate_hz = 250.0;            // control loop
  double command_timeout_s = 0.1;    // no command for this long: damping and a health fault
  double reply_timeout_s = 0.003;    // a motor's reply must arrive this long after its command was sent
  double motor_lost_s = 0.05;        // no reply from a motor for this long: the chain faults
  double limit_margin_rad = 0.1;     // measured position this far outside the limits: fault
  double motor_timeout_s = 0.05;     // the motor's own TIMEOUT register (0: off)
  double register_timeout_s = 0.02;  // one register read or write
  double startup_retry_s = 0.5;      // period of retries while a motor does not answer
  double stop_damping_s = 0.2;       // on stop: damping this long, then disable
  int realtime_priority = 40;        // SCHED_FIFO priority of the control thread (0: normal)
  double homing_velocity_rad_s = 0.3;  // homing: speed of the fastest joint
  double home_tolerance_rad = 0.02;    // homing ends when every joint is this close to home
  std::vector<MotorConfig> motors;

  // Every joint has a home_rad (read_chain_config accepts all or none): the chain homes after
  // enable.
  bool has_home() const { return !motors.empty() && motors.front().home_rad.has_value(); }
};

// Reads the chain in `section` (keys documented in docs/motor_drivers.md). `group` names the
// joint group. Throws config::ConfigError on a bad value, a duplicate id, more motors than a
// joint group holds, limits in the wrong order, a home_rad on some joints but not all, a
// home_rad outside its joint's limits.
ChainConfig read_chain_config(const config::Section& section, const std::string& group);

}  // namespace egomi::motors
