// Homing decisions of a motor chain: the limit check, the profile, arrival (chain_homing.hpp).
#include "services/motors/chain_homing.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace egomi::motors {

namespace {

constexpr int kConfirmingReadings =
    2;  // as the chain's other checks: one corrupt frame decides nothing
constexpr double kPositionSteps = 65535.0;  // the feedback's 16-bit position field

}  // namespace

ChainHoming::ChainHoming(const ChainConfig& config)
    : count_(std::min(config.motors.size(), kMaxMotorsPerChain)),
      homing_velocity_rad_s_(config.homing_velocity_rad_s),
      tolerance_rad_(config.home_tolerance_rad),
      period_s_(1.0 / config.rate_hz) {
  for (std::size_t i = 0; i < count_; ++i) {
    const auto& m = config.motors[i];
    home_rad_[i] = m.home_rad.value_or(0.0);
    min_rad_[i] = m.min_rad;
    max_rad_[i] = m.max_rad;
    max_velocity_rad_s_[i] = m.max_velocity_rad_s;
    max_acceleration_rad_s2_[i] = m.max_acceleration_rad_s2;
    labels_[i] = fmt::format("{} (id 0x{:02x})", m.joint, m.id);
  }
}

void ChainHoming::begin() {
  phase_ = Phase::kChecking;
  inside_readings_ = 0;
  outside_readings_.fill(0);
  refusal_.clear();
}

void ChainHoming::cancel() { phase_ = Phase::kOff; }

void ChainHoming::step() {
  if (phase_ == Phase::kMoving) ++steps_;
}

Setpoint ChainHoming::setpoint(std::size_t i) const {
  return profile_.at(i, static_cast<double>(steps_) * period_s_);
}

double ChainHoming::remaining_rad(const Readings& readings) const {
  double remaining = 0.0;
  for (std::size_t i = 0; i < count_; ++i) {
    remaining = std::max(remaining, std::abs(readings[i].position_rad - home_rad_[i]));
  }
  return remaining;
}

ChainHoming::Outcome ChainHoming::after_replies(const Readings& readings, bool estop) {
  if (phase_ == Phase::kOff) return Outcome::kContinue;
  if (estop) {
    begin();
    return Outcome::kContinue;
  }
  if (phase_ == Phase::kChecking) return check(readings);
  if (profile_.finished(static_cast<double>(steps_) * period_s_) &&
      remaining_rad(readings) <= tolerance_rad_) {
    phase_ = Phase::kOff;
    return Outcome::kHomed;
  }
  return Outcome::kContinue;
}

ChainHoming::Outcome ChainHoming::check(const Readings& readings) {
  const bool all_replied =
      std::all_of(readings.begin(), readings.begin() + static_cast<std::ptrdiff_t>(count_),
                  [](const HomingReading& r) { return r.replied; });
  if (!all_replied) {
    inside_readings_ = 0;
    outside_readings_.fill(0);
    return Outcome::kContinue;
  }
  bool all_inside = true;
  for (std::size_t i = 0; i < count_; ++i) {
    const auto& r = readings[i];
    const double resolution_rad = 2.0 * r.pmax_rad / kPositionSteps;
    const bool inside = r.position_rad >= min_rad_[i] - resolution_rad &&
                        r.position_rad <= max_rad_[i] + resolution_rad;
    outside_readings_[i] = inside ? 0 : outside_readings_[i] + 1;
    all_inside = all_inside && inside;
    if (outside_readings_[i] >= kConfirmingReadings) {
      phase_ = Phase::kOff;
      refusal_ = fmt::format(
          "{}: at {:.3f} rad, outside its limits [{:.3f}, {:.3f}]: not homing "
          "(move the joint inside its limits, then reset)",
          labels_[i], r.position_rad, min_rad_[i], max_rad_[i]);
      return Outcome::kRefused;
    }
  }
  inside_readings_ = all_inside ? inside_readings_ + 1 : 0;
  if (inside_readings_ < kConfirmingReadings) return Outcome::kContinue;
  HomingProfile::Joints start{};
  for (std::size_t i = 0; i < count_; ++i) start[i] = readings[i].position_rad;
  profile_ = HomingProfile(count_, start, home_rad_, homing_velocity_rad_s_, max_velocity_rad_s_,
                           max_acceleration_rad_s2_);
  steps_ = 0;
  if (remaining_rad(readings) <= tolerance_rad_) {
    phase_ = Phase::kOff;
    return Outcome::kHomed;
  }
  phase_ = Phase::kMoving;
  return Outcome::kContinue;
}

}  // namespace egomi::motors
