// Tests of services/math/head_pivot: the eye's place for zero angles and a quarter turn, the
// pitch convention (positive looks down), the eye-to-pivot distance under random angles, the
// angle round trip, and the blend that keeps the eye on its sphere about the pivot.
#include "services/math/head_pivot.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using test_support::RandomPoses;

constexpr double kTol = 1e-12;
constexpr double kPi = std::numbers::pi;

const Eigen::Vector3d kPivot_W(0.3, -0.2, 1.38);

double eye_to_pivot_m() { return std::hypot(kEyeAheadOfPivot_m, kEyeAbovePivot_m); }

TEST(HeadPivot, ZeroAnglesPutTheEyeAheadAndAboveLookingForwardUpright) {
  const Eigen::Isometry3d X_WH = head_pose_about_pivot(kPivot_W, 0.0, 0.0);
  EXPECT_LT((X_WH.translation() - (kPivot_W + Eigen::Vector3d(0.09, 0.0, 0.07))).norm(), kTol);
  EXPECT_LT((X_WH.linear() - Eigen::Matrix3d::Identity()).norm(), kTol);
  EXPECT_LT((eye_from_pivot_H() - Eigen::Vector3d(0.09, 0.0, 0.07)).norm(), kTol);
}

TEST(HeadPivot, QuarterTurnLeftPutsTheEyeToTheLeftLookingLeft) {
  const Eigen::Isometry3d X_WH = head_pose_about_pivot(kPivot_W, kPi / 2, 0.0);
  EXPECT_LT((X_WH.translation() - (kPivot_W + Eigen::Vector3d(0.0, 0.09, 0.07))).norm(), kTol);
  EXPECT_LT((X_WH.linear().col(0) - Eigen::Vector3d::UnitY()).norm(), kTol) << "optical axis along +y";
  EXPECT_LT((X_WH.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), kTol) << "still upright";
}

TEST(HeadPivot, PitchDownMovesTheEyeDownAndForwardAndLooksDown) {
  const Eigen::Isometry3d level = head_pose_about_pivot(kPivot_W, 0.0, 0.0);
  const double pitch = 40.0 * kPi / 180.0;
  const Eigen::Isometry3d down = head_pose_about_pivot(kPivot_W, 0.0, pitch);
  EXPECT_LT(down.translation().z(), level.translation().z() - 0.03);
  EXPECT_GT(down.translation().x(), level.translation().x() + 0.01);
  EXPECT_NEAR(down.translation().y(), kPivot_W.y(), kTol);
  EXPECT_NEAR(down.linear().col(0).z(), -std::sin(pitch), kTol) << "the optical axis points down";
  // Exactly the rotated offset: (0.09 cos p + 0.07 sin p, 0, 0.07 cos p - 0.09 sin p).
  const Eigen::Vector3d expected(0.09 * std::cos(pitch) + 0.07 * std::sin(pitch), 0.0,
                                 0.07 * std::cos(pitch) - 0.09 * std::sin(pitch));
  EXPECT_LT((down.translation() - kPivot_W - expected).norm(), kTol);
}

TEST(HeadPivot, TheEyeStaysAtItsDistanceFromThePivotAndTheAnglesRoundTrip) {
  constexpr std::uint64_t kSeed = 7101;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector3d p_WP = rng.position();
    const HeadAngles a{rng.uniform(-kPi, kPi), rng.uniform(-1.5, 1.5), rng.uniform(-kPi, kPi)};
    const Eigen::Isometry3d X_WH = head_pose_about_pivot(p_WP, a);
    ASSERT_NEAR((X_WH.translation() - p_WP).norm(), eye_to_pivot_m(), kTol) << "sample " << i;
    ASSERT_LT((neck_pivot_W(X_WH) - p_WP).norm(), kTol) << "sample " << i;
    const HeadAngles back = head_angles(X_WH.linear());
    ASSERT_NEAR(back.yaw_rad, a.yaw_rad, 1e-9) << "sample " << i;
    ASSERT_NEAR(back.pitch_rad, a.pitch_rad, 1e-9) << "sample " << i;
    ASSERT_NEAR(back.roll_rad, a.roll_rad, 1e-9) << "sample " << i;
  }
}

TEST(HeadPivot, StraightUpOrDownKeepsTheRotation) {
  for (const double pitch : {kPi / 2, -kPi / 2}) {
    const Eigen::Matrix3d R = head_rotation({0.7, pitch, 0.0});
    EXPECT_LT((head_rotation(head_angles(R)) - R).norm(), 1e-9) << "pitch " << pitch;
  }
}

TEST(HeadPivot, LookingAtAPointPutsItOnTheOpticalAxisFromTheEye) {
  constexpr std::uint64_t kSeed = 7102;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector3d p_WP = rng.position();
    const Eigen::Vector3d u = rng.unit_vector();
    if (std::abs(u.z()) > 0.95) continue;  // nearly straight up or down: yaw is ill-defined
    const Eigen::Vector3d p_WT = p_WP + rng.uniform(0.3, 3.0) * u;
    const double roll = rng.uniform(-0.3, 0.3);
    const HeadAngles a = head_angles_looking_at(p_WP, p_WT, roll);
    EXPECT_EQ(a.roll_rad, roll);
    const Eigen::Isometry3d X_WH = head_pose_about_pivot(p_WP, a);
    const Eigen::Vector3d to_target = (p_WT - X_WH.translation()).normalized();
    ASSERT_LT(to_target.cross(X_WH.linear().col(0)).norm(), 1e-9) << "sample " << i;
    ASSERT_GT(to_target.dot(X_WH.linear().col(0)), 0.0) << "sample " << i;
  }
}

TEST(HeadPivot, BlendKeepsTheEyeOnItsSphereAboutTheMovingPivot) {
  const Eigen::Vector3d p_WP_b = kPivot_W + Eigen::Vector3d(0.04, 0.0, -0.01);
  const Eigen::Isometry3d a = head_pose_about_pivot(kPivot_W, 0.0, 0.5);
  const Eigen::Isometry3d b = head_pose_about_pivot(p_WP_b, kPi / 2, 0.3, 0.1);
  EXPECT_LT((blend_head_about_pivot(a, b, 0.0).matrix() - a.matrix()).norm(), 1e-12);
  EXPECT_LT((blend_head_about_pivot(a, b, 1.0).matrix() - b.matrix()).norm(), 1e-12);
  for (double s = 0.1; s < 1.0; s += 0.1) {
    const Eigen::Isometry3d X = blend_head_about_pivot(a, b, s);
    const Eigen::Vector3d p_WP = kPivot_W + s * (p_WP_b - kPivot_W);
    EXPECT_LT((neck_pivot_W(X) - p_WP).norm(), kTol) << "s " << s;
    EXPECT_NEAR((X.translation() - p_WP).norm(), eye_to_pivot_m(), kTol) << "s " << s;
  }
  // Half way: the rotation is the slerp midpoint (the same angle to both ends).
  const Eigen::Matrix3d R_mid = blend_head_about_pivot(a, b, 0.5).linear();
  EXPECT_NEAR(Eigen::AngleAxisd(a.linear().transpose() * R_mid).angle(),
              Eigen::AngleAxisd(R_mid.transpose() * b.linear()).angle(), 1e-12);
}

}  // namespace
}  // namespace egomi::math
