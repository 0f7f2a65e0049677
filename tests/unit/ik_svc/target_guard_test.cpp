// TargetGuard: finite, layout, rot6d and workspace checks of target/ee.
#include <gtest/gtest.h>

#include <limits>

#include "ik_svc/target_guard.hpp"

namespace egomi::ik {
namespace {

math::EeVector good_target() {
  math::EeSample s;
  s.X_WL.translation() = Eigen::Vector3d(0.4, 0.25, 0.9);
  s.X_WR.translation() = Eigen::Vector3d(0.4, -0.25, 0.9);
  s.X_WH.translation() = Eigen::Vector3d(0.1, 0.0, 1.5);
  s.grip_left = 0.3;
  return math::pack_ee(s, math::Rot6dLayout::kColumns);
}

const TargetGuard kGuard(math::Rot6dLayout::kColumns, 2.5, -0.2);

TEST(TargetGuardTest, AcceptsAReasonableTarget) {
  const TargetCheck c = kGuard.check(good_target(), math::Rot6dLayout::kColumns);
  ASSERT_TRUE(c.sample);
  EXPECT_NEAR(c.sample->X_WR.translation().y(), -0.25, 1e-15);
  EXPECT_DOUBLE_EQ(c.sample->grip_left, 0.3);
}

TEST(TargetGuardTest, RejectsEachBadTargetWithItsReason) {
  for (int i = 0; i < math::kEeDim; ++i) {
    math::EeVector v = good_target();
    v[i] = (i % 2 == 0) ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
    EXPECT_EQ(kGuard.check(v, math::Rot6dLayout::kColumns).reason, "non_finite_target") << "index " << i;
  }
  EXPECT_EQ(kGuard.check(good_target(), math::Rot6dLayout::kRows).reason, "layout_mismatch");
  math::EeVector zero_rot = good_target();
  zero_rot.segment<6>(math::kHeadRot6d).setZero();
  EXPECT_EQ(kGuard.check(zero_rot, math::Rot6dLayout::kColumns).reason, "degenerate_rotation");
  math::EeVector far = good_target();
  far[math::kLeftPos] = 40.0;
  EXPECT_EQ(kGuard.check(far, math::Rot6dLayout::kColumns).reason, "absurd_target");
  math::EeVector low = good_target();
  low[math::kRightPos + 2] = -1.0;
  EXPECT_EQ(kGuard.check(low, math::Rot6dLayout::kColumns).reason, "absurd_target");
}

}  // namespace
}  // namespace egomi::ik
