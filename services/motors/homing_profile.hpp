// The path a motor chain follows to its home after enable: a straight line in joint space
// from the measured start to home, every joint arriving at the same time. One scalar
// s(t) in [0, 1] runs a trapezoid (constant acceleration, cruise, constant deceleration; a
// triangle when the line is too short to cruise) and joint i is start_i + s(t) (home_i -
// start_i). The trapezoid's speed and acceleration are the largest for which the fastest
// joint moves at most max_speed_rad_s, and every joint stays within its own velocity and
// acceleration limits.
//
// Pure: time is passed in (the chain counts its own cycles, so a late cycle slows the motion
// rather than making it jump). Units: rad, rad/s, rad/s², s; joint frame.
#pragma once

#include <array>
#include <cstddef>

#include "services/motors/chain_config.hpp"
#include "services/motors/joint_interpolator.hpp"

namespace egomi::motors {

class HomingProfile {
 public:
  using Joints = std::array<double, kMaxMotorsPerChain>;

  // A profile that is already at its end (every setpoint 0).
  HomingProfile() = default;
  // The first `count` entries of each array are used. max_speed_rad_s, max_velocity_rad_s and
  // max_acceleration_rad_s2 must be > 0 (ChainConfig checks them).
  HomingProfile(std::size_t count, const Joints& start_rad, const Joints& home_rad,
                double max_speed_rad_s, const Joints& max_velocity_rad_s,
                const Joints& max_acceleration_rad_s2);

  // Joint i's setpoint t_s after the start: start before 0, home from duration_s() on.
  Setpoint at(std::size_t i, double t_s) const;
  double duration_s() const { return duration_s_; }
  bool finished(double t_s) const { return t_s >= duration_s_; }

 private:
  double path(double t_s) const;           // s(t)
  double path_velocity(double t_s) const;  // ds/dt

  std::size_t count_ = 0;
  Joints start_rad_{};
  Joints delta_rad_{};
  double speed_ = 0.0;         // cruise ds/dt, 1/s
  double acceleration_ = 0.0;  // d²s/dt², 1/s²
  double ramp_s_ = 0.0;        // duration of the acceleration (and of the deceleration)
  double duration_s_ = 0.0;
};

}  // namespace egomi::motors
