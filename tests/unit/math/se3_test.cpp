// Tests of services/math/se3: pose <-> position + quaternion, exp/log on SO(3) and SE(3)
// (random round trips and the near-0 / near-pi corners), SO(3) projection and helpers.
#include "services/math/se3.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

#include <gtest/gtest.h>

#include "services/math/math_error.hpp"
#include "tests/unit/math/expect_math_error.hpp"
#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using test_support::pose_error;
using test_support::RandomPoses;
using test_support::so3_error;
using test_support::throws_math_error;

constexpr int kSamples = 10000;
constexpr double kTol = 1e-12;
constexpr double kPi = std::numbers::pi;

static_assert(std::is_base_of_v<std::invalid_argument, MathError>);

TEST(Se3, PoseQuaternionRoundTrip) {
  constexpr std::uint64_t kSeed = 1001;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  double worst_pose = 0.0;
  double worst_q = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector4d q = rng.unit_quaternion_xyzw();
    const Eigen::Vector3d p = rng.position();
    const Eigen::Isometry3d X = pose_from_pq(p, q);
    const PositionQuaternion pq = pq_from_pose(X);
    EXPECT_GE(pq.q_xyzw(3), 0.0);
    worst_q = std::max(worst_q, (pq.q_xyzw - q).cwiseAbs().maxCoeff());
    worst_q = std::max(worst_q, (pq.p - p).cwiseAbs().maxCoeff());
    worst_pose = std::max(worst_pose, pose_error(pose_from_pq(pq), X));
  }
  EXPECT_LT(worst_q, kTol);
  EXPECT_LT(worst_pose, kTol);
}

TEST(Se3, QuaternionIsNormalizedAndCanonical) {
  const Eigen::Vector4d q_scaled(0.0, 0.0, 2.0 * std::sin(0.4), 2.0 * std::cos(0.4));
  const Eigen::Isometry3d X = pose_from_pq(Eigen::Vector3d(1, 2, 3), q_scaled);
  EXPECT_LT(so3_error(X.linear()), kTol);
  EXPECT_NEAR(rotation_angle_rad(X.linear()), 0.8, kTol);
  // The negated quaternion is the same rotation; pq_from_pose returns w >= 0.
  const PositionQuaternion pq = pq_from_pose(pose_from_pq(Eigen::Vector3d::Zero(), -q_scaled));
  EXPECT_NEAR(pq.q_xyzw(2), std::sin(0.4), kTol);
  EXPECT_NEAR(pq.q_xyzw(3), std::cos(0.4), kTol);
  // w == 0: the first nonzero vector component is made positive.
  const PositionQuaternion half_turn =
      pq_from_pose(pose_from_pq(Eigen::Vector3d::Zero(), Eigen::Vector4d(0, -1, 0, 0)));
  EXPECT_LT((half_turn.q_xyzw - Eigen::Vector4d(0, 1, 0, 0)).norm(), kTol);
}

TEST(Se3, BadQuaternionThrows) {
  const Eigen::Vector3d p(0, 0, 0);
  EXPECT_TRUE(throws_math_error([&] { pose_from_pq(p, Eigen::Vector4d::Zero()); }, "norm"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(throws_math_error([&] { pose_from_pq(p, Eigen::Vector4d(nan, 0, 0, 1)); },
                                "non-finite"));
  EXPECT_TRUE(throws_math_error(
      [&] { pose_from_pq(Eigen::Vector3d(nan, 0, 0), Eigen::Vector4d(0, 0, 0, 1)); },
      "non-finite"));
}

TEST(Se3, ExpLogSo3RoundTrip) {
  constexpr std::uint64_t kSeed = 1002;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  double worst_R = 0.0;
  double worst_w = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Matrix3d R = rng.rotation();
    worst_R = std::max(worst_R, (exp_so3(log_so3(R)) - R).cwiseAbs().maxCoeff());
    const Eigen::Vector3d w = rng.unit_vector() * rng.uniform(0.0, kPi - 1e-6);
    worst_w = std::max(worst_w, (log_so3(exp_so3(w)) - w).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_R, kTol);
  EXPECT_LT(worst_w, kTol);
}

TEST(Se3, ExpLogSe3RoundTrip) {
  constexpr std::uint64_t kSeed = 1003;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  double worst_X = 0.0;
  double worst_xi = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Isometry3d X = rng.pose();
    worst_X = std::max(worst_X, pose_error(exp_se3(log_se3(X)), X));
    Vector6d xi;
    xi << rng.unit_vector() * rng.uniform(0.0, kPi - 1e-6), rng.position();
    worst_xi = std::max(worst_xi, (log_se3(exp_se3(xi)) - xi).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_X, kTol);
  EXPECT_LT(worst_xi, kTol);
}

TEST(Se3, TwistIsRotationFirstAndMatchesScrewMotion) {
  // Unit-time motion at angular rate theta about z with body velocity (1, 0, 0):
  // p = (sin(theta) / theta, (1 - cos(theta)) / theta, 0).
  const double theta = kPi / 2.0;
  Vector6d xi;
  xi << 0.0, 0.0, theta, 1.0, 0.0, 0.0;
  const Eigen::Isometry3d X = exp_se3(xi);
  EXPECT_LT((X.linear() - yaw_rotation(theta)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((X.translation() - Eigen::Vector3d(2.0 / kPi, 2.0 / kPi, 0.0)).norm(), kTol);
  // A pure translation's twist is [0; p].
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.1);
  Vector6d expected;
  expected << 0, 0, 0, 0.3, -0.2, 0.1;
  EXPECT_LT((log_se3(T) - expected).norm(), kTol);
}

TEST(Se3, TinyAnglesKeepRelativeAccuracy) {
  constexpr std::uint64_t kSeed = 1004;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (const double angle : {1e-12, 3e-9, 1e-6, 9.99e-4, 1.001e-3}) {
    SCOPED_TRACE("angle = " + std::to_string(angle));
    Vector6d xi;
    xi << rng.unit_vector() * angle, rng.position();
    const Vector6d back = log_se3(exp_se3(xi));
    EXPECT_LT((back.head<3>() - xi.head<3>()).norm() / angle, 1e-9);
    EXPECT_LT((back - xi).cwiseAbs().maxCoeff(), kTol);
    EXPECT_NEAR(rotation_angle_rad(exp_so3(xi.head<3>())), angle, angle * 1e-9);
  }
  EXPECT_EQ(pose_error(exp_se3(Vector6d::Zero()), Eigen::Isometry3d::Identity()), 0.0);
  EXPECT_EQ(log_so3(Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero());
}

TEST(Se3, AnglesNearPi) {
  constexpr std::uint64_t kSeed = 1005;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (int i = 0; i < 1000; ++i) {
    Vector6d xi;
    xi << rng.unit_vector() * (kPi - 1e-9), rng.position();
    const Eigen::Isometry3d X = exp_se3(xi);
    EXPECT_LT((log_se3(X) - xi).cwiseAbs().maxCoeff(), kTol) << "sample " << i;
    EXPECT_NEAR(rotation_angle_rad(X.linear()), kPi - 1e-9, kTol);
  }
  // Exactly pi: either sign of the rotation vector is valid; the pose must round-trip.
  for (const Eigen::Vector3d& axis :
       {Eigen::Vector3d(Eigen::Vector3d::UnitX()), Eigen::Vector3d(0.0, 0.6, 0.8)}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(kPi, axis).toRotationMatrix();
    const Eigen::Vector3d w = log_so3(R);
    EXPECT_NEAR(w.norm(), kPi, kTol);
    EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, kTol);
    EXPECT_LT((exp_so3(w) - R).cwiseAbs().maxCoeff(), kTol);
  }
}

TEST(Se3, ProjectToSo3) {
  constexpr std::uint64_t kSeed = 1006;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d R = rng.rotation();
    EXPECT_LT((project_to_so3(R) - R).cwiseAbs().maxCoeff(), kTol);
    Eigen::Matrix3d noisy = R;
    for (int k = 0; k < 9; ++k) noisy(k / 3, k % 3) += rng.uniform(-0.05, 0.05);
    EXPECT_LT(so3_error(project_to_so3(noisy)), kTol);
  }
  // A reflection projects to a rotation (det +1), flipping the weakest direction.
  const Eigen::Matrix3d reflection = Eigen::Vector3d(1.0, 1.0, -0.5).asDiagonal();
  const So3Projection projection = project_to_so3_with_svd(reflection);
  EXPECT_EQ(projection.det_sign, -1.0);
  EXPECT_LT((projection.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), kTol);
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(throws_math_error([&] { project_to_so3(bad); }, "non-finite"));
}

TEST(Se3, Helpers) {
  EXPECT_LT((yaw_rotation(kPi / 2.0) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY())
                .norm(),
            kTol);
  EXPECT_NEAR(rotation_angle_rad(yaw_rotation(-2.5)), 2.5, kTol);
  EXPECT_NEAR(rotation_angle_rad(yaw_rotation(kPi)), kPi, kTol);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(is_finite(X));
  X.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(is_finite(X));
  EXPECT_LT((skew(Eigen::Vector3d(1, 2, 3)) * Eigen::Vector3d(-1, 0.5, 2) -
             Eigen::Vector3d(1, 2, 3).cross(Eigen::Vector3d(-1, 0.5, 2)))
                .norm(),
            kTol);
}

}  // namespace
}  // namespace egomi::math
