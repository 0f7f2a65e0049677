// Homing without a bus: the straight-line profile (every joint arrives together, the fastest
// at most the homing speed, each within its own velocity and acceleration limits) and the
// chain's homing decisions (start only from inside the limits, confirmed by two readings;
// refuse naming the joint; homed when the line is done and every joint is within tolerance;
// an e-stop sends it back to checking).
#include <gtest/gtest.h>

#include <cmath>

#include "services/motors/chain_homing.hpp"
#include "services/motors/homing_profile.hpp"

namespace egomi::motors {
namespace {

constexpr double kPeriod_s = 0.004;

HomingProfile::Joints joints(std::initializer_list<double> values) {
  HomingProfile::Joints out{};
  std::size_t i = 0;
  for (double v : values) out[i++] = v;
  return out;
}

TEST(HomingProfile, AStraightLineEveryJointArrivingTogetherWithinTheLimits) {
  const auto start = joints({0.0, 0.0, 0.0, 0.3, -0.2, 0.1});
  const auto home = joints({0.0, 2.2, 0.9, -0.271, 0.0, 0.0});
  const auto vmax = joints({3, 3, 3, 3, 3, 3});
  const auto amax = joints({20, 20, 20, 2, 20, 20});
  const double speed = 0.3;
  const HomingProfile p(6, start, home, speed, vmax, amax);
  EXPECT_GT(p.duration_s(), 2.2 / speed);  // the longest joint at the homing speed, plus the ramps
  EXPECT_LT(p.duration_s(), 2.2 / speed + 1.0);
  double fastest = 0.0;
  const auto steps = static_cast<int>(std::ceil(p.duration_s() / kPeriod_s)) + 2;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * kPeriod_s;
    double s_ref = -1.0;
    for (std::size_t i = 0; i < 6; ++i) {
      const Setpoint now = p.at(i, t);
      const Setpoint before = p.at(i, t - kPeriod_s);
      const double step_speed = std::abs(now.position_rad - before.position_rad) / kPeriod_s;
      fastest = std::max(fastest, step_speed);
      ASSERT_LE(step_speed, speed + 1e-9) << "joint " << i << " at " << t;
      ASSERT_LE(std::abs(now.velocity_rad_s), speed + 1e-9);
      ASSERT_LE(std::abs(now.velocity_rad_s - before.velocity_rad_s) / kPeriod_s, amax[i] + 1e-6)
          << i;
      // On the line: the same fraction of the way for every joint that moves.
      const double delta = home[i] - start[i];
      if (std::abs(delta) < 0.1) continue;
      const double s = (now.position_rad - start[i]) / delta;
      if (s_ref < 0) s_ref = s;
      ASSERT_NEAR(s, s_ref, 1e-9) << "joint " << i << " at " << t;
    }
  }
  EXPECT_NEAR(fastest, speed, 1e-6);  // cruises at the homing speed
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(p.at(i, p.duration_s()).position_rad, home[i]);
    EXPECT_DOUBLE_EQ(p.at(i, p.duration_s() + 1.0).velocity_rad_s, 0.0);
    EXPECT_DOUBLE_EQ(p.at(i, 0.0).position_rad, start[i]);
  }
  EXPECT_TRUE(p.finished(p.duration_s()));
  EXPECT_FALSE(p.finished(p.duration_s() - kPeriod_s));
}

TEST(HomingProfile, AJointsOwnLimitsBoundTheWholeLine) {
  // Joint 1 may only move at 0.1 rad/s: the line slows so that it does.
  const HomingProfile p(2, joints({0, 0}), joints({1.0, 1.0}), 0.5, joints({2, 0.1}),
                        joints({20, 20}));
  EXPECT_NEAR(p.duration_s(), 10.0 + 0.1 / 20.0, 1e-9);
  EXPECT_NEAR(p.at(0, 5.0).velocity_rad_s, 0.1, 1e-12);
}

TEST(HomingProfile, ShortLinesAreATriangleAndAtHomeTakesNoTime) {
  // 1 mrad at 20 rad/s²: never reaches 0.3 rad/s.
  const HomingProfile p(1, joints({0}), joints({0.001}), 0.3, joints({3}), joints({20}));
  EXPECT_NEAR(p.duration_s(), 2.0 * std::sqrt(0.001 / 20.0), 1e-12);
  EXPECT_NEAR(p.at(0, p.duration_s() / 2).position_rad, 0.0005, 1e-12);
  EXPECT_LT(p.at(0, p.duration_s() / 2).velocity_rad_s, 0.3);
  const HomingProfile still(3, joints({0.1, 0.2, 0.3}), joints({0.1, 0.2, 0.3}), 0.3,
                            joints({3, 3, 3}), joints({20, 20, 20}));
  EXPECT_EQ(still.duration_s(), 0.0);
  EXPECT_TRUE(still.finished(0.0));
  EXPECT_DOUBLE_EQ(still.at(2, 0.0).position_rad, 0.3);
}

ChainConfig two_joints(double home0, double home1) {
  ChainConfig c;
  c.group = "neck";
  c.rate_hz = 1.0 / kPeriod_s;
  c.homing_velocity_rad_s = 0.5;
  c.home_tolerance_rad = 0.02;
  for (int i = 0; i < 2; ++i) {
    MotorConfig m;
    m.joint = "neck_" + std::to_string(i);
    m.id = static_cast<uint32_t>(i + 1);
    m.min_rad = 0.0;
    m.max_rad = 3.0;
    m.max_velocity_rad_s = 3.0;
    m.max_acceleration_rad_s2 = 20.0;
    m.home_rad = i == 0 ? home0 : home1;
    c.motors.push_back(m);
  }
  return c;
}

ChainHoming::Readings at(double q0, double q1, bool replied = true) {
  ChainHoming::Readings r{};
  r[0] = {replied, q0, 12.5};
  r[1] = {replied, q1, 12.5};
  return r;
}

TEST(ChainHoming, StartsFromInsideTheLimitsAfterTwoReadingsAndEndsWithinTolerance) {
  ChainHoming h(two_joints(1.0, 2.0));
  EXPECT_FALSE(h.active());
  h.begin();
  EXPECT_TRUE(h.active());
  EXPECT_EQ(h.after_replies(at(0.5, 0.5), false), ChainHoming::Outcome::kContinue);
  EXPECT_FALSE(h.moving()) << "one reading decides nothing";
  EXPECT_EQ(h.after_replies(at(0.5, 0.5, false), false), ChainHoming::Outcome::kContinue);
  EXPECT_FALSE(h.moving()) << "a motor without a reply restarts the check";
  EXPECT_EQ(h.after_replies(at(0.5, 0.5), false), ChainHoming::Outcome::kContinue);
  EXPECT_EQ(h.after_replies(at(0.5, 0.5), false), ChainHoming::Outcome::kContinue);
  ASSERT_TRUE(h.moving());
  EXPECT_NEAR(h.remaining_rad(at(0.5, 0.5)), 1.5, 1e-12);
  // Follow the line; the joints track it exactly here.
  double q0 = 0.5, q1 = 0.5;
  int cycles = 0;
  ChainHoming::Outcome outcome = ChainHoming::Outcome::kContinue;
  while (outcome == ChainHoming::Outcome::kContinue && cycles < 10000) {
    h.step();
    q0 = h.setpoint(0).position_rad;
    q1 = h.setpoint(1).position_rad;
    outcome = h.after_replies(at(q0, q1), false);
    ++cycles;
  }
  EXPECT_EQ(outcome, ChainHoming::Outcome::kHomed);
  EXPECT_FALSE(h.active());
  EXPECT_NEAR(q0, 1.0, 1e-9);
  EXPECT_NEAR(q1, 2.0, 1e-9);
  EXPECT_EQ(cycles, static_cast<int>(std::ceil(h.duration_s() / kPeriod_s - 1e-9)));
}

TEST(ChainHoming, TheLineDoneIsNotEnoughTheJointsMustBeThere) {
  ChainHoming h(two_joints(1.0, 1.0));
  h.begin();
  h.after_replies(at(0.9, 0.9), false);
  h.after_replies(at(0.9, 0.9), false);
  ASSERT_TRUE(h.moving());
  for (int k = 0; k < 1000; ++k) h.step();
  EXPECT_EQ(h.after_replies(at(1.0, 0.97), false), ChainHoming::Outcome::kContinue);  // 0.03 to go
  EXPECT_EQ(h.after_replies(at(1.0, 0.99), false), ChainHoming::Outcome::kHomed);
}

TEST(ChainHoming, AtHomeAlreadyIsHomedAtTheSecondReading) {
  ChainHoming h(two_joints(1.0, 2.0));
  h.begin();
  EXPECT_EQ(h.after_replies(at(1.005, 1.99), false), ChainHoming::Outcome::kContinue);
  EXPECT_EQ(h.after_replies(at(1.005, 1.99), false), ChainHoming::Outcome::kHomed);
}

TEST(ChainHoming, RefusesAJointOutsideItsLimitsNamingItButNotOnOneReading) {
  ChainHoming h(two_joints(1.0, 2.0));
  h.begin();
  EXPECT_EQ(h.after_replies(at(0.5, -0.05), false), ChainHoming::Outcome::kContinue);
  EXPECT_EQ(h.after_replies(at(0.5, 0.5), false),
            ChainHoming::Outcome::kContinue);  // a corrupt frame
  EXPECT_EQ(h.after_replies(at(0.5, -0.05), false), ChainHoming::Outcome::kContinue);
  EXPECT_EQ(h.after_replies(at(0.5, -0.05), false), ChainHoming::Outcome::kRefused);
  EXPECT_FALSE(h.active());
  EXPECT_NE(h.refusal().find("neck_1 (id 0x02): at -0.050 rad, outside its limits [0.000, 3.000]"),
            std::string::npos)
      << h.refusal();
}

TEST(ChainHoming, AJointRestingOnALimitIsInsideAtTheFeedbacksResolution) {
  // 0 rad encodes as 0x7FFF and decodes as -0.00019 rad (12.5 rad PMAX): inside [0, 3].
  ChainHoming h(two_joints(1.0, 1.0));
  h.begin();
  h.after_replies(at(-0.00019, 0.5), false);
  EXPECT_EQ(h.after_replies(at(-0.00019, 0.5), false), ChainHoming::Outcome::kContinue);
  EXPECT_TRUE(h.moving());
  ChainHoming beyond(two_joints(1.0, 1.0));
  beyond.begin();
  beyond.after_replies(at(-0.001, 0.5), false);
  EXPECT_EQ(beyond.after_replies(at(-0.001, 0.5), false), ChainHoming::Outcome::kRefused);
}

TEST(ChainHoming, AnEStopSendsItBackToCheckingFromWhereTheJointsAre) {
  ChainHoming h(two_joints(1.0, 1.0));
  h.begin();
  h.after_replies(at(0.2, 0.2), false);
  h.after_replies(at(0.2, 0.2), false);
  ASSERT_TRUE(h.moving());
  for (int k = 0; k < 50; ++k) h.step();
  EXPECT_EQ(h.after_replies(at(0.4, 0.4), true), ChainHoming::Outcome::kContinue);
  EXPECT_TRUE(h.active());
  EXPECT_FALSE(h.moving());
  // Released: two readings, then a new line from 0.5 (where the joints drifted to).
  h.after_replies(at(0.5, 0.5), false);
  h.after_replies(at(0.5, 0.5), false);
  ASSERT_TRUE(h.moving());
  h.step();
  EXPECT_NEAR(h.setpoint(0).position_rad, 0.5, 0.01);
}

}  // namespace
}  // namespace egomi::motors
