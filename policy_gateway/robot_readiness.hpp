// RobotReadiness: whether the robot is home and applying commands, from the drivers' health.
// The gateway sends no observation before every service named in `robot.wait_for_home`
// (arm_driver, neck_driver by default) reports ACTIVE on `health`, which a motor driver does
// only once its chains are homed to the nominal posture (docs/motor_drivers.md "Homing"):
// a policy must first see the robot in the posture its training data starts from. A driver
// whose last report is older than health_timeout_s, or not ACTIVE, makes the robot not ready
// again (no new observations; the ensembler's chunks run out and the drivers damp).
//
// Threading: update() from the DDS listener thread, ready()/waiting_for() from the inference
// thread; one mutex. Times are CLOCK_MONOTONIC nanoseconds supplied by the caller.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace egomi::gateway {

class RobotReadiness {
 public:
  RobotReadiness(std::vector<std::string> services, double health_timeout_s);

  // A health report of `service` (ignored unless it is one of the services waited for).
  void update(const std::string& service, bool active, int64_t receive_mono_ns);
  bool ready(int64_t now_mono_ns) const;
  // The services not ready at now, comma-separated ("" when ready).
  std::string waiting_for(int64_t now_mono_ns) const;

 private:
  struct Last {
    bool active = false;
    int64_t receive_mono_ns = 0;
    bool seen = false;
  };
  bool ready_locked(const Last& last, int64_t now_mono_ns) const;

  std::vector<std::string> services_;
  int64_t timeout_ns_;
  mutable std::mutex mutex_;
  std::map<std::string, Last> last_;
};

}  // namespace egomi::gateway
