// What a motor chain does between enable and its first command when its joints have a
// home_rad (docs/motor_drivers.md, "Homing"): the decisions, without a bus.
//
//   begin()        after enable: checking. Nothing moves (the chain damps) until two
//                  consecutive readings of every motor show every joint inside its limits
//                  [min_rad, max_rad] (compared at the feedback's resolution, one step of the
//                  16-bit position field, so a joint resting on a limit is inside; the
//                  chain's limit_margin_rad does not widen them). A joint outside them in two
//                  consecutive readings: kRefused, the chain faults and never moves.
//   moving         a HomingProfile from the measured positions to home, one control period
//                  per step(); the setpoints go out with the configured gains.
//   kHomed         the profile has finished and every measured joint is within
//                  home_tolerance_rad of home (at once when the joints start there).
//   e-stop         while engaged the chain damps and homing goes back to checking, so after
//                  the release it starts again from where the joints are.
//
// Threading: the chain's control thread only. Units: rad, s; joint frame.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "services/motors/chain_config.hpp"
#include "services/motors/homing_profile.hpp"
#include "services/motors/joint_interpolator.hpp"

namespace egomi::motors {

// One motor's reading as homing needs it (joint frame).
struct HomingReading {
  bool replied = false;  // a reply arrived this cycle
  double position_rad = 0.0;
  double pmax_rad = 12.5;  // the motor's PMAX register: the position field's range
};

class ChainHoming {
 public:
  enum class Outcome { kContinue, kRefused, kHomed };
  using Readings = std::array<HomingReading, kMaxMotorsPerChain>;

  ChainHoming() = default;
  // `config` must have a home on every joint (ChainConfig::has_home()).
  explicit ChainHoming(const ChainConfig& config);

  void begin();   // after enable
  void cancel();  // error or stop
  bool active() const { return phase_ != Phase::kOff; }
  bool moving() const { return phase_ == Phase::kMoving; }

  // While moving: advances the profile by one period; then setpoint(i) is this cycle's.
  void step();
  Setpoint setpoint(std::size_t i) const;

  // After each cycle's replies (and once with the enable replies). kRefused: refusal() says
  // which joint, where and its limits. kHomed: homing is over (active() is false).
  Outcome after_replies(const Readings& readings, bool estop);
  const std::string& refusal() const { return refusal_; }

  // The largest |position - home| over the joints.
  double remaining_rad(const Readings& readings) const;
  double duration_s() const { return profile_.duration_s(); }

 private:
  enum class Phase { kOff, kChecking, kMoving };
  Outcome check(const Readings& readings);

  std::size_t count_ = 0;
  HomingProfile::Joints home_rad_{};
  HomingProfile::Joints min_rad_{};
  HomingProfile::Joints max_rad_{};
  HomingProfile::Joints max_velocity_rad_s_{};
  HomingProfile::Joints max_acceleration_rad_s2_{};
  std::array<std::string, kMaxMotorsPerChain> labels_{};
  double homing_velocity_rad_s_ = 0.3;
  double tolerance_rad_ = 0.02;
  double period_s_ = 0.004;

  Phase phase_ = Phase::kOff;
  HomingProfile profile_;
  uint64_t steps_ = 0;
  int inside_readings_ = 0;
  std::array<int, kMaxMotorsPerChain> outside_readings_{};
  std::string refusal_;
};

}  // namespace egomi::motors
