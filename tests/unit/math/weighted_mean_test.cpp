// Tests of services/math/weighted_mean: identical poses, the chordal mean about a common
// axis (equal and unequal weights), linear positions, weight normalization, and every
// error case including cancelling rotations.
#include "services/math/weighted_mean.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "services/math/se3.hpp"
#include "tests/unit/math/expect_math_error.hpp"
#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using test_support::pose_error;
using test_support::RandomPoses;
using test_support::so3_error;
using test_support::throws_math_error;

constexpr double kTol = 1e-12;
constexpr double kPi = std::numbers::pi;

Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

TEST(WeightedSe3Mean, IdenticalPosesGiveThatPose) {
  constexpr std::uint64_t kSeed = 5001;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Isometry3d X = rng.pose();
    const Eigen::Isometry3d mean =
        weighted_se3_mean({X, X, X}, {rng.uniform(0, 1), rng.uniform(0.1, 1), 0.0});
    EXPECT_LT(pose_error(mean, X), kTol) << "sample " << i;
  }
  const Eigen::Isometry3d X = rng.pose();
  EXPECT_LT(pose_error(weighted_se3_mean({X}, {3.0}), X), kTol);
}

TEST(WeightedSe3Mean, EqualWeightsAboutACommonAxisGiveTheMidAngle) {
  constexpr std::uint64_t kSeed = 5002;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d axis = rng.unit_vector();
    const double a = rng.uniform(-kPi, kPi);
    const double b = a + rng.uniform(-3.0, 3.0);  // |a - b| < pi: (a + b) / 2 is the mean
    const Eigen::Vector3d p = Eigen::Vector3d::Zero();
    const Eigen::Isometry3d mean =
        weighted_se3_mean({pose(about(axis, a), p), pose(about(axis, b), p)}, {0.5, 0.5});
    EXPECT_LT((mean.linear() - about(axis, 0.5 * (a + b))).cwiseAbs().maxCoeff(), kTol)
        << "sample " << i;
  }
}

TEST(WeightedSe3Mean, UnequalWeightsFollowTheChordalFormula) {
  // Rotations about z by a and b: M's xy block is w1 Rz(a) + w2 Rz(b), so the mean angle
  // is atan2(w1 sin a + w2 sin b, w1 cos a + w2 cos b) (not the linear blend of angles).
  const double a = 0.2;
  const double b = 1.4;
  const double w1 = 3.0;
  const double w2 = 1.0;
  const Eigen::Isometry3d mean =
      weighted_se3_mean({pose(yaw_rotation(a), Eigen::Vector3d(1, 0, 0)),
                         pose(yaw_rotation(b), Eigen::Vector3d(0, 4, -2))},
                        {w1, w2});
  const double expected = std::atan2(w1 * std::sin(a) + w2 * std::sin(b),
                                     w1 * std::cos(a) + w2 * std::cos(b));
  EXPECT_LT((mean.linear() - yaw_rotation(expected)).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((mean.translation() - Eigen::Vector3d(0.75, 1.0, -0.5)).norm(), kTol);
}

TEST(WeightedSe3Mean, PositionsAreLinearAndWeightsNormalized) {
  constexpr std::uint64_t kSeed = 5003;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> weights;
  Eigen::Vector3d weighted_sum = Eigen::Vector3d::Zero();
  double weight_sum = 0.0;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Isometry3d X = pose(about(Eigen::Vector3d(1, 1, 0), rng.uniform(-0.3, 0.3)),
                                     rng.position());
    const double w = rng.uniform(0.0, 5.0);
    poses.push_back(X);
    weights.push_back(w);
    weighted_sum += w * X.translation();
    weight_sum += w;
  }
  const Eigen::Isometry3d mean = weighted_se3_mean(poses, weights);
  EXPECT_LT((mean.translation() - weighted_sum / weight_sum).norm(), kTol);
  EXPECT_LT(so3_error(mean.linear()), kTol);
  std::vector<double> scaled = weights;
  for (double& w : scaled) w *= 1e3;
  EXPECT_LT(pose_error(weighted_se3_mean(poses, scaled), mean), kTol);
}

TEST(WeightedSe3Mean, InputErrors) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(throws_math_error([] { weighted_se3_mean({}, {}); },
                                "weighted_se3_mean: no poses"));
  EXPECT_TRUE(throws_math_error([&] { weighted_se3_mean({I, I, I}, {1.0, 1.0}); },
                                "3 poses but 2 weights"));
  EXPECT_TRUE(throws_math_error([&] { weighted_se3_mean({I, I}, {1.0, -0.5}); },
                                "weight[1] = -0.5 is negative"));
  EXPECT_TRUE(throws_math_error([&] { weighted_se3_mean({I, I}, {nan, 1.0}); },
                                "weight[0] is not finite"));
  EXPECT_TRUE(throws_math_error([&] { weighted_se3_mean({I, I}, {1.0, inf}); },
                                "weight[1] is not finite"));
  EXPECT_TRUE(throws_math_error([&] { weighted_se3_mean({I, I}, {0.0, 0.0}); },
                                "weights sum to zero"));
  Eigen::Isometry3d bad = I;
  bad.translation().z() = nan;
  EXPECT_TRUE(throws_math_error([&] { weighted_se3_mean({I, bad}, {1.0, 1.0}); },
                                "pose[1] is not finite"));
}

TEST(WeightedSe3Mean, CancellingRotationsThrow) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d Rx_pi = pose(about(Eigen::Vector3d::UnitX(), kPi), zero);
  const Eigen::Isometry3d Ry_pi = pose(about(Eigen::Vector3d::UnitY(), kPi), zero);
  const Eigen::Isometry3d Rz_pi = pose(about(Eigen::Vector3d::UnitZ(), kPi), zero);
  // Identity and a half turn, equal weights: every rotation about x is a mean.
  EXPECT_TRUE(throws_math_error([&] { weighted_se3_mean({I, Rx_pi}, {1.0, 1.0}); },
                                "rotation mean ill-defined"));
  // Two half turns about perpendicular axes.
  EXPECT_TRUE(throws_math_error([&] { weighted_se3_mean({Rx_pi, Ry_pi}, {2.0, 2.0}); },
                                "rotation mean ill-defined"));
  // Four rotations summing to the zero matrix.
  EXPECT_TRUE(throws_math_error(
      [&] { weighted_se3_mean({I, Rx_pi, Ry_pi, Rz_pi}, {1.0, 1.0, 1.0, 1.0}); },
      "rotation mean ill-defined"));
  // Unequal weights make the same pair well defined: the heavier rotation wins.
  EXPECT_LT(pose_error(weighted_se3_mean({I, Rx_pi}, {0.6, 0.4}), I), kTol);
  EXPECT_LT(pose_error(weighted_se3_mean({I, Rx_pi}, {0.4, 0.6}), Rx_pi), kTol);
}

}  // namespace
}  // namespace egomi::math
