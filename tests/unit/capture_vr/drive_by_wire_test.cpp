// Drive-by-wire: the trigger -> closure mapping shared with egomi_gripper_trigger (dead
// band, clamping, NaN), nothing before the first frame, the held trigger and its stamp,
// sides that were never seen, and the silence timeout that stops commanding.
#include <gtest/gtest.h>

#include <cmath>

#include "capture_svc/vr/drive_by_wire.hpp"
#include "services/math/trigger_mapping.hpp"

namespace egomi::capture {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(TriggerMapping, DeadBandClampAndNan) {
  EXPECT_DOUBLE_EQ(math::closure_from_trigger(0.0), 0.0);
  EXPECT_DOUBLE_EQ(math::closure_from_trigger(0.05), 0.0);
  EXPECT_DOUBLE_EQ(math::closure_from_trigger(1.0), 1.0);
  EXPECT_NEAR(math::closure_from_trigger(0.525), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(math::closure_from_trigger(1.5), 1.0);
  EXPECT_DOUBLE_EQ(math::closure_from_trigger(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(math::closure_from_trigger(0.6, 0.2), 0.5);
  EXPECT_DOUBLE_EQ(math::closure_from_trigger(0.3, 0.0), 0.3);
  EXPECT_TRUE(std::isnan(math::closure_from_trigger(std::nan(""))));
  static_assert(math::closure_from_trigger(1.0) == 1.0);
}

TEST(DriveByWire, NothingBeforeTheFirstFrame) {
  const DriveByWire d;
  const auto c = d.tick(5 * kMs);
  EXPECT_FALSE(c[0].has_value());
  EXPECT_FALSE(c[1].has_value());
  EXPECT_FALSE(d.live(5 * kMs));
}

TEST(DriveByWire, HoldsTheLatestTriggerWithItsStamp) {
  DriveByWireOptions o;
  o.dead_band = 0.1;
  o.timeout_s = 0.25;
  DriveByWire d(o);
  d.on_frame(0.55, 1.0, 111, 100 * kMs);
  auto c = d.tick(101 * kMs);
  ASSERT_TRUE(c[0] && c[1]);
  EXPECT_FLOAT_EQ(c[0]->closure, 0.5F);
  EXPECT_FLOAT_EQ(c[0]->trigger, 0.55F);
  EXPECT_EQ(c[0]->stamp_ns, 111);
  EXPECT_FLOAT_EQ(c[1]->closure, 1.0F);
  // A frame without the right gamepad keeps the right side's held value and stamp.
  d.on_frame(0.1, std::nullopt, 222, 120 * kMs);
  c = d.tick(121 * kMs);
  ASSERT_TRUE(c[0] && c[1]);
  EXPECT_FLOAT_EQ(c[0]->closure, 0.0F);
  EXPECT_EQ(c[0]->stamp_ns, 222);
  EXPECT_FLOAT_EQ(c[1]->closure, 1.0F);
  EXPECT_EQ(c[1]->stamp_ns, 111);
  // The same held commands on every tick until the next frame.
  c = d.tick(300 * kMs);
  ASSERT_TRUE(c[0]);
  EXPECT_EQ(c[0]->stamp_ns, 222);
}

TEST(DriveByWire, ASideNeverSeenIsNotCommanded) {
  DriveByWire d;
  d.on_frame(std::nullopt, 0.5, 1, 0);
  const auto c = d.tick(1 * kMs);
  EXPECT_FALSE(c[0].has_value());
  EXPECT_TRUE(c[1].has_value());
}

TEST(DriveByWire, NonFiniteTriggersAreIgnored) {
  DriveByWire d;
  d.on_frame(0.5, 0.5, 1, 0);
  d.on_frame(std::nan(""), INFINITY, 2, 1 * kMs);
  const auto c = d.tick(2 * kMs);
  ASSERT_TRUE(c[0] && c[1]);
  EXPECT_EQ(c[0]->stamp_ns, 1);
  EXPECT_FALSE(std::isnan(c[1]->closure));
}

TEST(DriveByWire, StopsCommandingWhenThePageGoesSilent) {
  DriveByWireOptions o;
  o.timeout_s = 0.25;
  DriveByWire d(o);
  d.on_frame(0.9, 0.9, 1, 1000 * kMs);
  EXPECT_TRUE(d.tick(1250 * kMs)[0].has_value());
  EXPECT_FALSE(d.tick(1251 * kMs)[0].has_value());
  EXPECT_FALSE(d.tick(1251 * kMs)[1].has_value());
  EXPECT_FALSE(d.live(5000 * kMs));
  // A frame revives it.
  d.on_frame(0.2, std::nullopt, 2, 6000 * kMs);
  const auto c = d.tick(6001 * kMs);
  ASSERT_TRUE(c[0] && c[1]);
  EXPECT_EQ(c[1]->stamp_ns, 1);
}

}  // namespace
}  // namespace egomi::capture
