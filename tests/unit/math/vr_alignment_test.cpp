// Tests of services/math/vr_alignment: OpenXR axis conversion, the base frame from the
// first timestep (known case, yaw wrap at +-pi, vertical axes, cancelling yaws) and the
// order of the calibration chain.
#include "services/math/vr_alignment.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "services/math/se3.hpp"
#include "tests/unit/math/expect_math_error.hpp"
#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using test_support::pose_error;
using test_support::throws_math_error;

constexpr double kTol = 1e-12;
constexpr double kPi = std::numbers::pi;

double rad(double deg) { return deg * kPi / 180.0; }

Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// An end-effector pose whose z axis is the unit vector z_V (any roll about it).
Eigen::Isometry3d with_z_axis(const Eigen::Vector3d& z_V, double roll_rad = 0.3) {
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z_V).toRotationMatrix() *
      yaw_rotation(roll_rad);
  return pose(R, Eigen::Vector3d(0.2, -0.1, 1.0));
}

// z axis at the given yaw and pitch above the horizontal (degrees).
Eigen::Isometry3d pointing(double yaw_deg, double pitch_deg = 0.0) {
  const double y = rad(yaw_deg);
  const double p = rad(pitch_deg);
  return with_z_axis(Eigen::Vector3d(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y),
                                     std::sin(p)));
}

const Eigen::Isometry3d kHead = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 1.6));

TEST(OpenxrToRobot, MapsForwardUpAndRight) {
  const Eigen::Matrix3d M = openxr_to_robot_rotation();
  EXPECT_LT((M * Eigen::Vector3d(0, 0, -1) - Eigen::Vector3d::UnitX()).norm(), kTol);
  EXPECT_LT((M * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d::UnitZ()).norm(), kTol);
  EXPECT_LT((M * Eigen::Vector3d(1, 0, 0) + Eigen::Vector3d::UnitY()).norm(), kTol);
  EXPECT_NEAR(M.determinant(), 1.0, kTol);
  // A device 1 m forward and 0.5 m up, turned left by 30 deg about OpenXR up (+y).
  const Eigen::Isometry3d X_openxr =
      pose(Eigen::AngleAxisd(rad(30), Eigen::Vector3d::UnitY()).toRotationMatrix(),
           Eigen::Vector3d(0, 0.5, -1));
  const Eigen::Isometry3d X = openxr_to_robot(X_openxr);
  EXPECT_LT((X.translation() - Eigen::Vector3d(1, 0, 0.5)).norm(), kTol);
  EXPECT_LT((X.linear() - yaw_rotation(rad(30))).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT(pose_error(openxr_to_robot(Eigen::Isometry3d::Identity()),
                       Eigen::Isometry3d::Identity()),
            kTol);
}

TEST(VrAlignment, KnownConfiguration) {
  // Projected z axes at 30 and 50 deg (different pitches): circular mean 40 deg.
  const VrAlignment a = compute_vr_alignment_details(pointing(30, -20), pointing(50, 10), kHead);
  EXPECT_TRUE(a.used_left);
  EXPECT_TRUE(a.used_right);
  EXPECT_NEAR(a.yaw_rad, rad(40), kTol);
  Eigen::Isometry3d X_VB_expected = pose(yaw_rotation(rad(40)), Eigen::Vector3d(1, 2, 0));
  EXPECT_LT(pose_error(a.X_BV, X_VB_expected.inverse()), kTol);
  // The head sits above the base origin; the mean direction is the base's +x.
  EXPECT_LT((a.X_BV * kHead.translation() - Eigen::Vector3d(0, 0, 1.6)).norm(), kTol);
  const Eigen::Vector3d mean_dir_V(std::cos(rad(40)), std::sin(rad(40)), 0);
  EXPECT_LT((a.X_BV.linear() * mean_dir_V - Eigen::Vector3d::UnitX()).norm(), kTol);
  EXPECT_LT(pose_error(compute_vr_alignment(pointing(30, -20), pointing(50, 10), kHead),
                       a.X_BV),
            kTol);
}

TEST(VrAlignment, YawWrapsAtPlusMinusPi) {
  const VrAlignment a = compute_vr_alignment_details(pointing(179), pointing(-179), kHead);
  EXPECT_NEAR(std::abs(a.yaw_rad), kPi, kTol);  // 180 deg, not 0
  EXPECT_LT((a.X_BV.linear() - yaw_rotation(-kPi)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_NEAR(compute_vr_alignment_details(pointing(170), pointing(-160), kHead).yaw_rad,
              rad(-175), kTol);
  const VrAlignment exact = compute_vr_alignment_details(pointing(180), pointing(180), kHead);
  EXPECT_GT(exact.yaw_rad, 0.0);  // reported in (-pi, pi]
}

TEST(VrAlignment, VerticalAxisIsExcluded) {
  for (const Eigen::Vector3d& vertical : {Eigen::Vector3d(Eigen::Vector3d::UnitZ()),
                                          Eigen::Vector3d(-Eigen::Vector3d::UnitZ())}) {
    const VrAlignment a =
        compute_vr_alignment_details(with_z_axis(vertical), pointing(70, 45), kHead);
    EXPECT_FALSE(a.used_left);
    EXPECT_TRUE(a.used_right);
    EXPECT_NEAR(a.yaw_rad, rad(70), kTol);
  }
  // 0.5 deg from vertical is excluded; 1.5 deg is used (its yaw alone: -120 deg).
  const VrAlignment near = compute_vr_alignment_details(pointing(-120), pointing(10, 89.5), kHead);
  EXPECT_FALSE(near.used_right);
  EXPECT_NEAR(near.yaw_rad, rad(-120), kTol);
  const VrAlignment tilted =
      compute_vr_alignment_details(with_z_axis(Eigen::Vector3d::UnitZ()), pointing(10, 88.5),
                                   kHead);
  EXPECT_TRUE(tilted.used_right);
  EXPECT_NEAR(tilted.yaw_rad, rad(10), 1e-9);
}

TEST(VrAlignment, BothVerticalThrows) {
  EXPECT_TRUE(throws_math_error(
      [] {
        compute_vr_alignment(with_z_axis(Eigen::Vector3d::UnitZ()),
                             with_z_axis(-Eigen::Vector3d::UnitZ()), kHead);
      },
      "vr alignment: both end-effector z axes are vertical"));
}

TEST(VrAlignment, OppositeYawsThrow) {
  for (const double other : {180.0, 179.0, -179.5}) {
    SCOPED_TRACE("other yaw (deg) = " + std::to_string(other));
    EXPECT_TRUE(throws_math_error(
        [other] { compute_vr_alignment(pointing(0, 30), pointing(other, -30), kHead); },
        "vr alignment: end-effector yaws cancel"));
  }
  EXPECT_NEAR(compute_vr_alignment_details(pointing(0), pointing(170), kHead).yaw_rad, rad(85),
              kTol);
}

TEST(VrAlignment, NonFiniteInputThrows) {
  Eigen::Isometry3d head = kHead;
  head.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(throws_math_error([&] { compute_vr_alignment(pointing(0), pointing(10), head); },
                                "vr alignment: non-finite"));
}

TEST(RigCalibration, DefaultsAreIdentity) {
  const RigCalibration c;
  for (const Eigen::Isometry3d* X :
       {&c.X_GF_left, &c.X_GF_right, &c.X_FT_left, &c.X_FT_right, &c.X_HC}) {
    EXPECT_EQ(X->matrix(), Eigen::Matrix4d::Identity());
  }
}

TEST(RigCalibration, ChainComposesInDocumentedOrder) {
  const Eigen::Isometry3d X_BV = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1, 0, 0));
  const Eigen::Isometry3d X_VG = pose(yaw_rotation(kPi / 2), Eigen::Vector3d(1, 1, 1));
  const Eigen::Isometry3d X_GF =
      pose(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(),
           Eigen::Vector3d(0.05, 0, 0));
  const Eigen::Isometry3d X_FT = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.1));
  // By hand: TCP (0, 0, 0.1) in F -> (0.05, -0.1, 0) in G -> (1.1, 1.05, 1) in V -> B.
  const Eigen::Isometry3d X_BT = apply_calibration(X_BV, X_VG, X_GF, X_FT);
  EXPECT_LT((X_BT.translation() - Eigen::Vector3d(0.1, 1.05, 1.0)).norm(), kTol);
  EXPECT_LT(pose_error(X_BT, X_BV * X_VG * X_GF * X_FT), kTol);
  EXPECT_GT(pose_error(X_BT, X_FT * X_GF * X_VG * X_BV), 0.1);  // the order matters
  EXPECT_GT(pose_error(X_BT, X_BV * X_VG * X_FT * X_GF), 0.01);

  RigCalibration c;
  c.X_GF_right = X_GF;
  c.X_FT_right = X_FT;
  EXPECT_LT(pose_error(tcp_in_base(X_BV, X_VG, c, Hand::kRight), X_BT), kTol);
  EXPECT_LT(pose_error(tcp_in_base(X_BV, X_VG, c, Hand::kLeft), X_BV * X_VG), kTol);

  const Eigen::Isometry3d X_HC = pose(yaw_rotation(0.2), Eigen::Vector3d(0.08, 0, -0.03));
  EXPECT_LT(pose_error(head_camera_in_base(X_BV, X_VG, X_HC), X_BV * X_VG * X_HC), kTol);
  EXPECT_GT(pose_error(head_camera_in_base(X_BV, X_VG, X_HC), X_HC * X_VG * X_BV), 0.01);
}

}  // namespace
}  // namespace egomi::math
