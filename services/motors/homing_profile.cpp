// The straight-line trapezoid to a chain's home (homing_profile.hpp).
#include "services/motors/homing_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace egomi::motors {

namespace {

// Joints closer to home than this do not move and do not bound the speed.
constexpr double kStill_rad = 1e-9;

}  // namespace

HomingProfile::HomingProfile(std::size_t count, const Joints& start_rad, const Joints& home_rad,
                             double max_speed_rad_s, const Joints& max_velocity_rad_s,
                             const Joints& max_acceleration_rad_s2)
    : count_(std::min(count, kMaxMotorsPerChain)), start_rad_(start_rad) {
  double longest_rad = 0.0;
  double speed = std::numeric_limits<double>::infinity();
  double acceleration = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count_; ++i) {
    delta_rad_[i] = home_rad[i] - start_rad[i];
    const double d = std::abs(delta_rad_[i]);
    if (d < kStill_rad) continue;
    longest_rad = std::max(longest_rad, d);
    speed = std::min(speed, max_velocity_rad_s[i] / d);
    acceleration = std::min(acceleration, max_acceleration_rad_s2[i] / d);
  }
  if (longest_rad < kStill_rad) return;  // at home: duration 0
  speed = std::min(speed, max_speed_rad_s / longest_rad);
  acceleration_ = acceleration;
  if (speed * speed / acceleration >= 1.0) {
    // Too short to reach the speed: accelerate over the first half, brake over the second.
    ramp_s_ = std::sqrt(1.0 / acceleration);
    speed_ = acceleration * ramp_s_;
    duration_s_ = 2.0 * ramp_s_;
  } else {
    speed_ = speed;
    ramp_s_ = speed / acceleration;
    duration_s_ = ramp_s_ + 1.0 / speed;
  }
}

double HomingProfile::path(double t_s) const {
  if (t_s <= 0.0) return 0.0;
  if (t_s >= duration_s_) return 1.0;
  if (t_s < ramp_s_) return 0.5 * acceleration_ * t_s * t_s;
  if (t_s < duration_s_ - ramp_s_)
    return 0.5 * acceleration_ * ramp_s_ * ramp_s_ + speed_ * (t_s - ramp_s_);
  const double left_s = duration_s_ - t_s;
  return 1.0 - 0.5 * acceleration_ * left_s * left_s;
}

double HomingProfile::path_velocity(double t_s) const {
  if (t_s <= 0.0 || t_s >= duration_s_) return 0.0;
  if (t_s < ramp_s_) return acceleration_ * t_s;
  if (t_s < duration_s_ - ramp_s_) return speed_;
  return acceleration_ * (duration_s_ - t_s);
}

Setpoint HomingProfile::at(std::size_t i, double t_s) const {
  if (i >= count_) return {};
  return {start_rad_[i] + path(t_s) * delta_rad_[i], path_velocity(t_s) * delta_rad_[i]};
}

}  // namespace egomi::motors
