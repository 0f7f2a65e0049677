// Tests of services/math/ee_vector: the 29-D layout (golden indices), pack/unpack round
// trips in both rot6d layouts, re-orthonormalization on unpack, chunks, and NaN errors.
#include "services/math/ee_vector.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/math/se3.hpp"
#include "tests/unit/math/expect_math_error.hpp"
#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using test_support::RandomPoses;
using test_support::sample_error;
using test_support::so3_error;
using test_support::throws_math_error;

constexpr int kSamples = 10000;
constexpr double kTol = 1e-12;

static_assert(kLeftRot6d == 0 && kLeftPos == 6 && kLeftGrip == 9);
static_assert(kRightRot6d == 10 && kRightPos == 16 && kRightGrip == 19);
static_assert(kHeadRot6d == 20 && kHeadPos == 26 && kEeDim == 29);
static_assert(EeVector::RowsAtCompileTime == 29);

Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

TEST(EeVector, GoldenLayout) {
  EeSample s;
  s.X_WL = pose(yaw_rotation(0.3), Eigen::Vector3d(0.1, 0.2, 0.3));
  s.X_WR = pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                Eigen::Vector3d(1.1, 1.2, 1.3));
  s.X_WH = pose(Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                Eigen::Vector3d(2.1, 2.2, 2.3));
  s.grip_left = 0.25;
  s.grip_right = 0.75;
  for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
    const EeVector v = pack_ee(s, layout);
    EXPECT_EQ(v.segment<6>(0), encode_rot6d(s.X_WL.linear(), layout));
    EXPECT_EQ(v.segment<3>(6), Eigen::Vector3d(0.1, 0.2, 0.3));
    EXPECT_EQ(v(9), 0.25);
    EXPECT_EQ(v.segment<6>(10), encode_rot6d(s.X_WR.linear(), layout));
    EXPECT_EQ(v.segment<3>(16), Eigen::Vector3d(1.1, 1.2, 1.3));
    EXPECT_EQ(v(19), 0.75);
    EXPECT_EQ(v.segment<6>(20), encode_rot6d(s.X_WH.linear(), layout));
    EXPECT_EQ(v.segment<3>(26), Eigen::Vector3d(2.1, 2.2, 2.3));
  }
  // Columns layout: the left hand's first column (cos, sin, 0) of Rz(0.3) leads the vector.
  const EeVector v = pack_ee(s);
  EXPECT_EQ(v(0), std::cos(0.3));
  EXPECT_EQ(v(1), std::sin(0.3));
  EXPECT_EQ(v(2), 0.0);
}

TEST(EeVector, RoundTripBothLayouts) {
  constexpr std::uint64_t kSeed = 3001;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
    SCOPED_TRACE(std::string(to_string(layout)));
    double worst_sample = 0.0;
    double worst_vector = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const EeSample s = rng.ee_sample();
      const EeVector v = pack_ee(s, layout);
      const EeSample back = unpack_ee(v, layout);
      worst_sample = std::max(worst_sample, sample_error(back, s));
      worst_vector = std::max(worst_vector, (pack_ee(back, layout) - v).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst_sample, kTol);
    EXPECT_LT(worst_vector, kTol);
  }
}

TEST(EeVector, UnpackReorthonormalizes) {
  constexpr std::uint64_t kSeed = 3002;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  EeVector v = pack_ee(rng.ee_sample());
  for (const int start : {kLeftRot6d, kRightRot6d, kHeadRot6d}) {
    for (int k = 0; k < 6; ++k) v(start + k) = 1.7 * v(start + k) + rng.uniform(-0.2, 0.2);
  }
  const EeSample s = unpack_ee(v);
  EXPECT_LT(so3_error(s.X_WL.linear()), kTol);
  EXPECT_LT(so3_error(s.X_WR.linear()), kTol);
  EXPECT_LT(so3_error(s.X_WH.linear()), kTol);
}

TEST(EeVector, ChunkRoundTrip) {
  constexpr std::uint64_t kSeed = 3003;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  std::vector<EeSample> samples;
  for (int k = 0; k < 40; ++k) samples.push_back(rng.ee_sample());
  const EeChunk chunk = pack_ee_chunk(samples, Rot6dLayout::kRows);
  ASSERT_EQ(chunk.rows(), 40);
  EXPECT_EQ(chunk.row(7).transpose(), pack_ee(samples[7], Rot6dLayout::kRows));
  const std::vector<EeSample> back = unpack_ee_chunk(chunk, Rot6dLayout::kRows);
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_LT(sample_error(back[k], samples[k]), kTol) << "step " << k;
  }
  EXPECT_EQ(pack_ee_chunk({}).rows(), 0);
}

TEST(EeVector, NonFiniteValuesThrowNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const EeVector good = pack_ee(EeSample{});
  EeVector v = good;
  v(kRightGrip) = nan;
  EXPECT_TRUE(throws_math_error([&] { unpack_ee(v); }, "index 19 (right grip)"));
  v = good;
  v(kHeadPos + 2) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(throws_math_error([&] { unpack_ee(v); }, "index 28 (head position)"));
  v = good;
  v(kLeftRot6d + 1) = nan;
  EXPECT_TRUE(throws_math_error([&] { unpack_ee(v); }, "index 1 (left rot6d)"));
  v = good;
  v.segment<6>(kRightRot6d).setZero();
  EXPECT_TRUE(throws_math_error([&] { unpack_ee(v); }, "ee_vector: right: rot6d: first vector"));

  EeChunk chunk(3, kEeDim);
  chunk.rowwise() = good.transpose();
  chunk(2, kLeftPos) = nan;
  EXPECT_TRUE(throws_math_error([&] { unpack_ee_chunk(chunk); }, "chunk row 2: ee_vector"));

  EeSample s;
  s.grip_left = nan;
  EXPECT_FALSE(is_finite(s));
  EXPECT_TRUE(throws_math_error([&] { pack_ee(s); }, "non-finite left grip"));
  s = EeSample{};
  s.X_WH.translation().y() = nan;
  EXPECT_TRUE(throws_math_error([&] { pack_ee(s); }, "non-finite head pose"));
  EXPECT_TRUE(is_finite(EeSample{}));
}

}  // namespace
}  // namespace egomi::math
