// JointInterpolator: 25 Hz targets become loop-rate setpoints that reach the target, never
// exceed the velocity and acceleration limits, do not overshoot a held target, and start
// from the seeded position.
#include "services/motors/joint_interpolator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace egomi::motors {
namespace {

constexpr double kDt = 1.0 / 250.0;
constexpr double kTargetPeriod = 1.0 / 25.0;
constexpr double kTol = 1e-9;

struct Limits {
  double v_max;
  double a_max;
};

// Runs `ticks` loop ticks, feeding a new target every 10 ticks from target_at(t), and checks
// the limits on every tick. Returns the final setpoint.
template <class TargetAt>
Setpoint run(JointInterpolator& ip, Limits l, int ticks, TargetAt target_at) {
  Setpoint prev = ip.setpoint();
  for (int k = 0; k < ticks; ++k) {
    if (k % 10 == 0) ip.set_target(target_at(k * kDt), kTargetPeriod);
    const Setpoint sp = ip.step(kDt);
    EXPECT_LE(std::abs(sp.velocity_rad_s), l.v_max + kTol) << "tick " << k;
    EXPECT_LE(std::abs(sp.velocity_rad_s - prev.velocity_rad_s) / kDt, l.a_max + 1e-6) << "tick " << k;
    EXPECT_NEAR(sp.position_rad - prev.position_rad, sp.velocity_rad_s * kDt, kTol) << "tick " << k;
    prev = sp;
  }
  return prev;
}

TEST(JointInterpolator, HoldsTheSeededPositionBeforeAnyTarget) {
  JointInterpolator ip(2.0, 20.0);
  ip.reset(0.7);
  for (int k = 0; k < 100; ++k) {
    const Setpoint sp = ip.step(kDt);
    ASSERT_DOUBLE_EQ(sp.position_rad, 0.7);
    ASSERT_DOUBLE_EQ(sp.velocity_rad_s, 0.0);
  }
}

TEST(JointInterpolator, AStepTargetIsReachedWithinLimitsAndWithoutOvershoot) {
  const Limits l{2.0, 20.0};
  JointInterpolator ip(l.v_max, l.a_max);
  ip.reset(0.0);
  double max_position = 0.0;
  Setpoint prev = ip.setpoint();
  ip.set_target(1.0, kTargetPeriod);
  for (int k = 0; k < 500; ++k) {
    const Setpoint sp = ip.step(kDt);
    EXPECT_LE(std::abs(sp.velocity_rad_s), l.v_max + kTol);
    EXPECT_LE(std::abs(sp.velocity_rad_s - prev.velocity_rad_s) / kDt, l.a_max + 1e-6);
    max_position = std::max(max_position, sp.position_rad);
    prev = sp;
  }
  EXPECT_NEAR(prev.position_rad, 1.0, 1e-9);
  EXPECT_NEAR(prev.velocity_rad_s, 0.0, 1e-9);
  EXPECT_LE(max_position, 1.0 + 1e-9);
  // Time-optimal bound: accelerate to 2 rad/s (0.1 s, 0.1 rad), cruise, brake: 0.6 s; the
  // limiter must not be much slower than that.
  JointInterpolator again(l.v_max, l.a_max);
  again.reset(0.0);
  again.set_target(1.0, kTargetPeriod);
  int ticks = 0;
  while (std::abs(again.step(kDt).position_rad - 1.0) > 1e-3 && ticks < 1000) ++ticks;
  EXPECT_LT(ticks * kDt, 0.6 * 1.2);
}

TEST(JointInterpolator, TracksASlowSineWithSmallLag) {
  const Limits l{3.0, 30.0};
  JointInterpolator ip(l.v_max, l.a_max);
  ip.reset(0.0);
  const auto target = [](double t) { return 0.5 * std::sin(2.0 * M_PI * 0.5 * t); };
  run(ip, l, 250, target);  // settle for one second
  double worst = 0.0;
  for (int k = 250; k < 1250; ++k) {
    if (k % 10 == 0) ip.set_target(target(k * kDt), kTargetPeriod);
    const Setpoint sp = ip.step(kDt);
    // The reference lags the targets by one target period; compare with that.
    worst = std::max(worst, std::abs(sp.position_rad - target((k + 1) * kDt - kTargetPeriod)));
  }
  EXPECT_LT(worst, 0.02) << "lag behind the 25 Hz stream";
}

TEST(JointInterpolator, RandomTargetsNeverBreakTheLimits) {
  const uint32_t seed = 20261213;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const Limits l{1.5, 8.0};
  JointInterpolator ip(l.v_max, l.a_max);
  ip.reset(0.0);
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  run(ip, l, 5000, [&](double) { return u(rng); });
}

TEST(JointInterpolator, ResetRestartsAtRestWherever) {
  JointInterpolator ip(2.0, 20.0);
  ip.reset(0.0);
  ip.set_target(1.0, kTargetPeriod);
  for (int k = 0; k < 20; ++k) ip.step(kDt);
  ASSERT_GT(ip.setpoint().velocity_rad_s, 0.0);
  ip.reset(-0.3);
  const Setpoint sp = ip.step(kDt);
  EXPECT_DOUBLE_EQ(sp.position_rad, -0.3);
  EXPECT_DOUBLE_EQ(sp.velocity_rad_s, 0.0);
}

}  // namespace
}  // namespace egomi::motors
