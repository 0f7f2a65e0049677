// Velocity- and acceleration-limited interpolation of joint targets (joint_interpolator.hpp).
#include "services/motors/joint_interpolator.hpp"

#include <algorithm>
#include <cmath>

namespace egomi::motors {

JointInterpolator::JointInterpolator(double max_velocity_rad_s, double max_acceleration_rad_s2)
    : max_velocity_rad_s_(max_velocity_rad_s), max_acceleration_rad_s2_(max_acceleration_rad_s2) {}

void JointInterpolator::reset(double position_rad) {
  setpoint_ = {position_rad, 0.0};
  reference_rad_ = position_rad;
  target_rad_ = position_rad;
  segment_velocity_rad_s_ = 0.0;
  segment_remaining_s_ = 0.0;
}

void JointInterpolator::set_target(double target_rad, double period_s) {
  target_rad_ = target_rad;
  segment_remaining_s_ = std::max(period_s, 1e-6);
  segment_velocity_rad_s_ = (target_rad - reference_rad_) / segment_remaining_s_;
}

Setpoint JointInterpolator::step(double dt_s) {
  // Stage 1: the reference.
  if (segment_remaining_s_ > dt_s) {
    reference_rad_ += segment_velocity_rad_s_ * dt_s;
    segment_remaining_s_ -= dt_s;
  } else {
    reference_rad_ = target_rad_;
    segment_remaining_s_ = 0.0;
    segment_velocity_rad_s_ = 0.0;
  }
  // Stage 2: follow it within the limits. The velocity that would close the gap this tick,
  // bounded by v_max and by the speed from which a_max still stops on the reference (or the
  // reference's own speed while it moves); then the change of velocity bounded by a_max * dt.
  const double a = max_acceleration_rad_s2_;
  const double error_rad = reference_rad_ - setpoint_.position_rad;
  // Braking by a * dt per tick covers v^2 / (2a) + v * dt / 2: the largest v that still stops
  // within |error|.
  const double stop_speed =
      a * (std::sqrt(dt_s * dt_s / 4.0 + 2.0 * std::abs(error_rad) / a) - dt_s / 2.0);
  const double reference_speed = segment_remaining_s_ > 0 ? std::abs(segment_velocity_rad_s_) : 0.0;
  const double speed_bound = std::min(max_velocity_rad_s_, std::max(stop_speed, reference_speed));
  const double wanted = std::clamp(error_rad / dt_s, -speed_bound, speed_bound);
  const double dv = a * dt_s;
  const double v = std::clamp(wanted, setpoint_.velocity_rad_s - dv, setpoint_.velocity_rad_s + dv);
  setpoint_.velocity_rad_s = v;
  setpoint_.position_rad += v * dt_s;
  return setpoint_;
}

}  // namespace egomi::motors
