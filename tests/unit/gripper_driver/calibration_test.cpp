// Calibration: normalised closure, speed, force and current against the 2F-85's 0..255 units.
#include <gtest/gtest.h>

#include "gripper_driver/calibration.hpp"

namespace egomi::gripper {
namespace {

TEST(Calibration, MapsClosureBetweenTheReportedOpenAndClosedPositions) {
  const Calibration c(3, 228);
  EXPECT_EQ(c.position_raw(0.0F), 3);
  EXPECT_EQ(c.position_raw(1.0F), 228);
  EXPECT_EQ(c.position_raw(0.5F), 116);  // 3 + 112.5, rounded half away from zero
  EXPECT_EQ(c.position_raw(-0.3F), 3);
  EXPECT_EQ(c.position_raw(1.7F), 228);
  EXPECT_FLOAT_EQ(c.closure(3), 0.0F);
  EXPECT_FLOAT_EQ(c.closure(228), 1.0F);
  EXPECT_FLOAT_EQ(c.closure(0), 0.0F);
  EXPECT_FLOAT_EQ(c.closure(255), 1.0F);
  for (int raw = 3; raw <= 228; ++raw) {
    EXPECT_EQ(c.position_raw(c.closure(static_cast<uint8_t>(raw))), raw);
  }
}

TEST(Calibration, SpeedForceAndCurrent) {
  EXPECT_EQ(Calibration::speed_raw(0.0F), 0);
  EXPECT_EQ(Calibration::speed_raw(1.0F), 255);
  EXPECT_EQ(Calibration::force_raw(0.5F), 128);
  EXPECT_EQ(Calibration::force_raw(2.0F), 255);
  EXPECT_FLOAT_EQ(Calibration::current_A(50), 0.5F);
}

TEST(CalibrationDeath, OpenMustBeBelowClosed) {
  EXPECT_DEATH(Calibration(200, 100), "open_raw 200 must be below closed_raw 100");
}

}  // namespace
}  // namespace egomi::gripper
