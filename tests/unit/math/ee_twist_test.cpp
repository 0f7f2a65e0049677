// EeTwist: the finite-difference twist carries a sample onto the next one exactly, a
// constant twist extrapolates a uniformly moving pose exactly, and the packed layout is
// [w_L v_L w_R v_R w_H v_H].
#include <gtest/gtest.h>

#include "services/math/ee_twist.hpp"
#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using test_support::RandomPoses;
using test_support::seed_trace;

double pose_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

TEST(EeTwistTest, TheTwistBetweenTwoSamplesCarriesTheFirstOntoTheSecond) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE(seed_trace(seed));
    RandomPoses rng(seed);
    const EeSample a = rng.ee_sample();
    EeSample b = a;
    // Within pi of each other, where the rotation log is unique.
    const auto step = [&](const Eigen::Isometry3d& X) {
      Eigen::Isometry3d out = X;
      out.linear() = exp_so3(rng.uniform(0.0, 3.0) * rng.unit_vector()) * X.linear();
      out.translation() += Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      return out;
    };
    b.X_WL = step(a.X_WL);
    b.X_WR = step(a.X_WR);
    b.X_WH = step(a.X_WH);
    const double dt_s = rng.uniform(0.01, 0.1);
    const EeSample c = extrapolate(a, twist_between(a, b, dt_s), dt_s);
    EXPECT_LT(pose_distance(c.X_WL, b.X_WL), 1e-9);
    EXPECT_LT(pose_distance(c.X_WR, b.X_WR), 1e-9);
    EXPECT_LT(pose_distance(c.X_WH, b.X_WH), 1e-9);
    EXPECT_EQ(c.grip_left, a.grip_left);
    EXPECT_EQ(c.grip_right, a.grip_right);
  }
}

TEST(EeTwistTest, AHeadYawingAtAConstantRateIsPredictedAhead) {
  EeSample s;
  s.X_WH.translation() = Eigen::Vector3d(0.3, 0.0, 1.4);
  const double rate_rad_s = 2.0;
  EeSample later = s;
  later.X_WH.linear() = yaw_rotation(rate_rad_s * 0.04);
  const EeTwist V = twist_between(s, later, 0.04);
  EXPECT_NEAR(V.V_W[2][2], rate_rad_s, 1e-12);
  const EeSample ahead = extrapolate(s, V, 0.07);
  EXPECT_LT((ahead.X_WH.linear() - yaw_rotation(rate_rad_s * 0.07)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ahead.X_WH.translation() - s.X_WH.translation()).norm(), 1e-15);
}

TEST(EeTwistTest, PackedLayoutIsAngularThenLinearPerEffector) {
  EeTwist V;
  for (int e = 0; e < 3; ++e) {
    for (int k = 0; k < 6; ++k) V.V_W[static_cast<std::size_t>(e)][k] = 10 * e + k;
  }
  const auto packed = pack_twist(V);
  for (int i = 0; i < kEeTwistDim; ++i) EXPECT_EQ(packed[static_cast<std::size_t>(i)], 10 * (i / 6) + i % 6);
  const EeTwist back = unpack_twist(packed.data());
  for (std::size_t e = 0; e < 3; ++e) EXPECT_EQ(back.V_W[e], V.V_W[e]);
  EXPECT_TRUE(is_finite(back));
  V.V_W[1][4] = std::nan("");
  EXPECT_FALSE(is_finite(V));
}

}  // namespace
}  // namespace egomi::math
