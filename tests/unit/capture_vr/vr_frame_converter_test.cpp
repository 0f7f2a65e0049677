// The OpenXR (y up, -z forward) -> robot (z up, x forward) conversion of whole frames:
// known poses (looking down OpenXR -z is robot +x; a yaw about OpenXR +y is a yaw about
// robot +z), the closed form p -> (-z, -x, y), q -> (-qz, -qx, qy, qw), randomized round
// trips (fixed seed), stamps and the display-time mapping, thumbstick and absent hands.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "capture_svc/vr/vr_frame_converter.hpp"
#include "services/math/se3.hpp"
#include "services/math/vr_alignment.hpp"

namespace egomi::capture {
namespace {

XrPose xr_pose(double px, double py, double pz, const Eigen::Quaterniond& q) {
  XrPose p;
  p.p = {px, py, pz};
  p.q = {q.x(), q.y(), q.z(), q.w()};
  return p;
}

Eigen::Vector3d position(const msg::Pose& p) {
  return {p.position_m().x(), p.position_m().y(), p.position_m().z()};
}
Eigen::Quaterniond orientation(const msg::Pose& p) {
  return Eigen::Quaterniond(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z());
}

PageFrame frame_with_head(const XrPose& head) {
  PageFrame f;
  f.seq = 3;
  f.t_display_ms = 5000.0;
  f.t_sent_ms = 4990.0;
  f.space = "local-floor";
  f.head_tracked = true;
  f.X_SH = head;
  return f;
}

TEST(VrFrameConversion, LookingDownOpenXrMinusZIsRobotPlusX) {
  const PageFrame f = frame_with_head(xr_pose(0.0, 1.6, -2.0, Eigen::Quaterniond::Identity()));
  const msg::VrFrame m = to_vr_frame(f, FrameTiming{}, 0);
  // A point 2 m straight ahead (OpenXR -z) at eye height 1.6 m (OpenXR +y).
  EXPECT_TRUE(position(m.X_VH()).isApprox(Eigen::Vector3d(2.0, 0.0, 1.6), 1e-12));
  // The headset's own forward axis (its robot x) is the world's forward.
  const Eigen::Matrix3d R = orientation(m.X_VH()).toRotationMatrix();
  EXPECT_TRUE(R.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(VrFrameConversion, YawAboutOpenXrUpIsYawAboutRobotUp) {
  const double yaw = 0.7;
  const Eigen::Quaterniond q_xr(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
  const msg::VrFrame m = to_vr_frame(frame_with_head(xr_pose(0.3, 1.5, 0.1, q_xr)), FrameTiming{}, 0);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(orientation(m.X_VH()).isApprox(expected, 1e-12));
  // The head looks left of forward: its x axis has a positive robot y component.
  const Eigen::Vector3d forward = orientation(m.X_VH()) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(forward.y(), std::sin(yaw), 1e-12);
  // OpenXR x (right) 0.3 is robot y -0.3; OpenXR z (back) 0.1 is robot x -0.1.
  EXPECT_TRUE(position(m.X_VH()).isApprox(Eigen::Vector3d(-0.1, -0.3, 1.5), 1e-12));
}

TEST(VrFrameConversion, ClosedFormForRandomPoses) {
  std::mt19937 rng(20261213);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    q.normalize();
    const XrPose x = xr_pose(n(rng), n(rng), n(rng), q);
    PageFrame f = frame_with_head(x);
    XrController c;
    c.tracked = true;
    c.X_SG = x;
    f.left = c;
    const msg::VrFrame m = to_vr_frame(f, FrameTiming{}, 0);
    const Eigen::Vector3d p_expected(-x.p[2], -x.p[0], x.p[1]);
    Eigen::Quaterniond q_expected(q.w(), -q.z(), -q.x(), q.y());
    if (q_expected.w() < 0) q_expected.coeffs() *= -1.0;
    for (const msg::Pose* pose : {&m.X_VH(), &m.left().X_VG()}) {
      EXPECT_TRUE(position(*pose).isApprox(p_expected, 1e-12)) << "seed 20261213, pose " << i;
      EXPECT_TRUE(orientation(*pose).coeffs().isApprox(q_expected.coeffs(), 1e-12)) << "seed 20261213, pose " << i;
      EXPECT_GE(pose->orientation().w(), 0.0);
    }
  }
}

TEST(VrFrameConversion, RoundTripThroughTheInverseConversion) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix3d M = math::openxr_to_robot_rotation();
  for (int i = 0; i < 100; ++i) {
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    q.normalize();
    const XrPose x = xr_pose(n(rng), n(rng), n(rng), q);
    const msg::VrFrame m = to_vr_frame(frame_with_head(x), FrameTiming{}, 0);
    Eigen::Isometry3d X_robot = Eigen::Isometry3d::Identity();
    X_robot.linear() = orientation(m.X_VH()).toRotationMatrix();
    X_robot.translation() = position(m.X_VH());
    Eigen::Isometry3d back = Eigen::Isometry3d::Identity();
    back.linear() = M.transpose() * X_robot.linear() * M;
    back.translation() = M.transpose() * X_robot.translation();
    EXPECT_TRUE(back.matrix().isApprox(to_isometry(x).matrix(), 1e-12)) << "seed 7, pose " << i;
  }
}

TEST(VrFrameConversion, StampsOffsetAndDisplayTime) {
  FrameTiming t;
  t.stamp_ns = 1'700'000'000'000'000'000;
  t.clock_offset_ns = 1'699'999'995'000'000'000;  // host minus page
  const msg::VrFrame m = to_vr_frame(frame_with_head(xr_pose(0, 0, 0, Eigen::Quaterniond::Identity())), t, 42);
  EXPECT_EQ(m.stamp_ns(), t.stamp_ns);
  EXPECT_EQ(m.clock_offset_ns(), t.clock_offset_ns);
  EXPECT_EQ(m.display_time_ns(), 1'699'999'995'000'000'000 + 5'000'000'000);
  EXPECT_EQ(m.seq(), 42U);
  EXPECT_TRUE(m.head_tracked());
}

TEST(VrFrameConversion, ControllersGamepadAndAbsentHands) {
  PageFrame f = frame_with_head(xr_pose(0, 0, 0, Eigen::Quaterniond::Identity()));
  f.head_tracked = false;
  XrController c;
  c.tracked = false;
  c.has_gamepad = true;
  c.trigger = 0.75;
  c.squeeze = 0.5;
  c.buttons = 0x11;
  c.thumbstick = {0.5, -0.25};
  f.right = c;
  const msg::VrFrame m = to_vr_frame(f, FrameTiming{}, 0);
  EXPECT_FALSE(m.head_tracked());
  EXPECT_EQ(position(m.X_VH()), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(m.X_VH().orientation().w(), 1.0);
  EXPECT_FALSE(m.left().tracked());
  EXPECT_FLOAT_EQ(m.left().trigger(), 0.0F);
  EXPECT_FALSE(m.right().tracked());
  EXPECT_DOUBLE_EQ(m.right().X_VG().orientation().w(), 1.0);
  EXPECT_FLOAT_EQ(m.right().trigger(), 0.75F);
  EXPECT_FLOAT_EQ(m.right().squeeze(), 0.5F);
  EXPECT_EQ(m.right().buttons(), 0x11U);
  EXPECT_FLOAT_EQ(m.right().thumbstick()[0], 0.5F);
  EXPECT_FLOAT_EQ(m.right().thumbstick()[1], 0.25F);  // WebXR -0.25 (forward) is +0.25 forward
}

}  // namespace
}  // namespace egomi::capture
