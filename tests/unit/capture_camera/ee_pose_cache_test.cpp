// EePoseCache: state/ee's head and TCP poses for the simulated cameras; nothing before the
// first state, non-finite states rejected (the previous pose kept), both rot6d layouts.
#include <gtest/gtest.h>

#include <cmath>

#include "capture_svc/camera/ee_pose_cache.hpp"
#include "services/math/se3.hpp"

namespace egomi::camera {
namespace {

msg::EeState state_of(const math::EeSample& s, math::Rot6dLayout layout) {
  msg::EeState m;
  m.layout(layout == math::Rot6dLayout::kRows ? msg::ROT6D_ROWS : msg::ROT6D_COLUMNS);
  const math::EeVector v = math::pack_ee(s, layout);
  for (int i = 0; i < math::kEeDim; ++i) m.ee()[static_cast<std::size_t>(i)] = v[i];
  return m;
}

math::EeSample sample(double head_yaw_rad) {
  math::EeSample s;
  s.X_WH.translation() = Eigen::Vector3d(0.1, 0.0, 1.45);
  s.X_WH.linear() = math::yaw_rotation(head_yaw_rad);
  s.X_WL.translation() = Eigen::Vector3d(0.4, 0.3, 0.9);
  s.X_WR.translation() = Eigen::Vector3d(0.4, -0.3, 0.9);
  return s;
}

TEST(EePoseCache, NothingBeforeTheFirstState) {
  EePoseCache cache;
  EXPECT_EQ(cache.pose(PoseSource::kHead), std::nullopt);
  EXPECT_EQ(cache.pose(PoseSource::kLeftHand), std::nullopt);
}

TEST(EePoseCache, HeadAndHandPosesInBothLayouts) {
  for (const auto layout : {math::Rot6dLayout::kColumns, math::Rot6dLayout::kRows}) {
    EePoseCache cache;
    ASSERT_TRUE(cache.update(state_of(sample(0.7), layout)));
    const auto head = cache.pose(PoseSource::kHead);
    ASSERT_TRUE(head);
    EXPECT_TRUE(head->isApprox(sample(0.7).X_WH, 1e-9));
    EXPECT_NEAR(cache.pose(PoseSource::kLeftHand)->translation().y(), 0.3, 1e-12);
    EXPECT_NEAR(cache.pose(PoseSource::kRightHand)->translation().y(), -0.3, 1e-12);
    EXPECT_EQ(cache.pose(PoseSource::kFixed), std::nullopt);
  }
}

TEST(EePoseCache, RejectsNonFiniteStatesAndKeepsThePreviousPose) {
  EePoseCache cache;
  ASSERT_TRUE(cache.update(state_of(sample(0.2), math::Rot6dLayout::kColumns)));
  msg::EeState bad = state_of(sample(1.0), math::Rot6dLayout::kColumns);
  bad.ee()[27] = std::nan("");
  EXPECT_FALSE(cache.update(bad));
  msg::EeState degenerate = state_of(sample(1.0), math::Rot6dLayout::kColumns);
  for (int i = 20; i < 26; ++i) degenerate.ee()[static_cast<std::size_t>(i)] = 0.0;
  EXPECT_FALSE(cache.update(degenerate));
  EXPECT_TRUE(cache.pose(PoseSource::kHead)->isApprox(sample(0.2).X_WH, 1e-9));
}

}  // namespace
}  // namespace egomi::camera
