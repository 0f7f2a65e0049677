// Turns one joint's targets, arriving at the commander's rate (25 Hz from ik_svc), into a
// setpoint per control-loop tick that never exceeds the joint's velocity and acceleration
// limits. Two stages:
//   1. a reference that moves linearly from where it was to each new target over the time
//      the commander takes between targets (measured, clamped), then holds;
//   2. a limiter that follows the reference with |v| <= v_max and |a| <= a_max, braking in
//      time so that it stops on a held reference without overshoot.
// Before the first target, and after reset(), the setpoint holds the seeded position.
//
// Threading: one thread (the chain's control thread). Units: rad, rad/s, rad/s², s.
#pragma once

#include <cstdint>

namespace egomi::motors {

struct Setpoint {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
};

class JointInterpolator {
 public:
  JointInterpolator() = default;
  JointInterpolator(double max_velocity_rad_s, double max_acceleration_rad_s2);

  // Restarts at position_rad, at rest, with the reference holding there.
  void reset(double position_rad);

  // A new target that should be reached about `period_s` from now (the commander's period).
  void set_target(double target_rad, double period_s);

  // Advances by dt_s and returns the new setpoint.
  Setpoint step(double dt_s);

  const Setpoint& setpoint() const { return setpoint_; }
  double reference_rad() const { return reference_rad_; }

 private:
  double max_velocity_rad_s_ = 1.0;
  double max_acceleration_rad_s2_ = 1.0;
  Setpoint setpoint_;
  double reference_rad_ = 0.0;
  double segment_velocity_rad_s_ = 0.0;  // of the reference, while it moves
  double segment_remaining_s_ = 0.0;
  double target_rad_ = 0.0;
};

}  // namespace egomi::motors
