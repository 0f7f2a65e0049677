// Tests of services/math/relative: model input relative to the right hand and action
// chunks relative to each end-effector's pose now, their inverses (struct and packed
// forms, both layouts), a hand-computed case, frame invariance and error reporting.
#include "services/math/relative.hpp"

#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/math/se3.hpp"
#include "tests/unit/math/expect_math_error.hpp"
#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using test_support::pose_error;
using test_support::RandomPoses;
using test_support::sample_error;
using test_support::throws_math_error;

constexpr int kSamples = 10000;
constexpr int kChunkSteps = 40;
constexpr int kChunks = 250;  // 250 chunks x 40 steps x 3 end-effectors = 30,000 poses
constexpr double kTol = 1e-12;
constexpr double kHalfPi = std::numbers::pi / 2.0;

Eigen::Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

std::vector<EeSample> random_chunk(RandomPoses* rng) {
  std::vector<EeSample> chunk;
  for (int k = 0; k < kChunkSteps; ++k) chunk.push_back(rng->ee_sample());
  return chunk;
}

TEST(RelativeInput, HandComputedCase) {
  EeSample W;
  W.X_WR = pose(yaw_rotation(kHalfPi), Eigen::Vector3d(1, 0, 0));
  W.X_WL = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 1, 0));
  W.X_WH = pose(yaw_rotation(kHalfPi), Eigen::Vector3d(1, 0, 1.5));
  W.grip_left = 0.2;
  W.grip_right = 0.9;
  const EeSample rel = to_relative_input(W);
  EXPECT_LT(pose_error(rel.X_WR, W.X_WR), kTol);  // right hand stays in the world
  // The left hand is 1 m along world +y, which is the right hand's +x.
  EXPECT_LT(pose_error(rel.X_WL, pose(yaw_rotation(-kHalfPi), Eigen::Vector3d(1, 0, 0))),
            kTol);
  EXPECT_LT(pose_error(rel.X_WH, pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1.5))),
            kTol);
  EXPECT_EQ(rel.grip_left, 0.2);
  EXPECT_EQ(rel.grip_right, 0.9);
}

TEST(RelativeInput, RoundTrip) {
  constexpr std::uint64_t kSeed = 4001;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  double worst = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const EeSample W = rng.ee_sample();
    const EeSample rel = to_relative_input(W);
    worst = std::max(worst, sample_error(from_relative_input(rel), W));
    worst = std::max(worst, pose_error(W.X_WR * rel.X_WL, W.X_WL));
  }
  EXPECT_LT(worst, kTol);
}

TEST(RelativeInput, PackedRoundTripBothLayouts) {
  constexpr std::uint64_t kSeed = 4002;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
    SCOPED_TRACE(std::string(to_string(layout)));
    double worst = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const EeSample W = rng.ee_sample();
      const EeVector v_W = pack_ee(W, layout);
      const EeVector v_rel = to_relative_input(v_W, layout);
      const EeVector expected = pack_ee(to_relative_input(W), layout);
      worst = std::max(worst, (v_rel - expected).cwiseAbs().maxCoeff());
      worst = std::max(worst, (from_relative_input(v_rel, layout) - v_W).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, kTol);
  }
}

TEST(RelativeChunk, EachEndEffectorRelativeToItsOwnPoseNow) {
  constexpr std::uint64_t kSeed = 4003;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  const EeSample now = rng.ee_sample();
  EeSample step = rng.ee_sample();
  const std::vector<EeSample> rel = chunk_to_relative({now, step}, now);
  ASSERT_EQ(rel.size(), 2u);
  EXPECT_LT(pose_error(rel[0].X_WL, Eigen::Isometry3d::Identity()), kTol);
  EXPECT_LT(pose_error(rel[0].X_WR, Eigen::Isometry3d::Identity()), kTol);
  EXPECT_LT(pose_error(rel[0].X_WH, Eigen::Isometry3d::Identity()), kTol);
  EXPECT_LT(pose_error(rel[1].X_WL, now.X_WL.inverse() * step.X_WL), kTol);
  EXPECT_LT(pose_error(rel[1].X_WR, now.X_WR.inverse() * step.X_WR), kTol);
  EXPECT_LT(pose_error(rel[1].X_WH, now.X_WH.inverse() * step.X_WH), kTol);
  EXPECT_EQ(rel[1].grip_left, step.grip_left);  // grips stay absolute
  EXPECT_EQ(rel[1].grip_right, step.grip_right);
  EXPECT_TRUE(chunk_to_relative({}, now).empty());
}

TEST(RelativeChunk, RoundTrip) {
  constexpr std::uint64_t kSeed = 4004;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  double worst = 0.0;
  for (int c = 0; c < kChunks; ++c) {
    const EeSample now = rng.ee_sample();
    const std::vector<EeSample> chunk_W = random_chunk(&rng);
    const std::vector<EeSample> back = chunk_to_absolute(chunk_to_relative(chunk_W, now), now);
    ASSERT_EQ(back.size(), chunk_W.size());
    for (std::size_t k = 0; k < back.size(); ++k) {
      worst = std::max(worst, sample_error(back[k], chunk_W[k]));
    }
  }
  EXPECT_LT(worst, kTol);
}

TEST(RelativeChunk, PackedRoundTripBothLayouts) {
  constexpr std::uint64_t kSeed = 4005;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
    SCOPED_TRACE(std::string(to_string(layout)));
    double worst = 0.0;
    for (int c = 0; c < kChunks; ++c) {
      const EeSample now = rng.ee_sample();
      const std::vector<EeSample> chunk_W = random_chunk(&rng);
      const EeChunk packed_W = pack_ee_chunk(chunk_W, layout);
      const EeVector now_v = pack_ee(now, layout);
      const EeChunk packed_rel = chunk_to_relative(packed_W, now_v, layout);
      ASSERT_EQ(packed_rel.rows(), kChunkSteps);
      const EeChunk expected_rel = pack_ee_chunk(chunk_to_relative(chunk_W, now), layout);
      worst = std::max(worst, (packed_rel - expected_rel).cwiseAbs().maxCoeff());
      const EeChunk back = chunk_to_absolute(packed_rel, now_v, layout);
      worst = std::max(worst, (back - packed_W).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, kTol);
  }
}

TEST(RelativeChunk, InvariantToTheWorldFrame) {
  constexpr std::uint64_t kSeed = 4006;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  const Eigen::Isometry3d X_AW = rng.pose();
  const auto moved = [&X_AW](EeSample s) {
    s.X_WL = X_AW * s.X_WL;
    s.X_WR = X_AW * s.X_WR;
    s.X_WH = X_AW * s.X_WH;
    return s;
  };
  const EeSample now = rng.ee_sample();
  const std::vector<EeSample> chunk_W = random_chunk(&rng);
  std::vector<EeSample> chunk_A;
  for (const EeSample& s : chunk_W) chunk_A.push_back(moved(s));
  const std::vector<EeSample> rel_W = chunk_to_relative(chunk_W, now);
  const std::vector<EeSample> rel_A = chunk_to_relative(chunk_A, moved(now));
  for (std::size_t k = 0; k < rel_W.size(); ++k) {
    EXPECT_LT(sample_error(rel_A[k], rel_W[k]), kTol) << "step " << k;
  }
}

TEST(RelativeChunk, PackedErrorsNameTheRowOrTheObservation) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const EeVector good = pack_ee(EeSample{});
  EeChunk chunk(4, kEeDim);
  chunk.rowwise() = good.transpose();
  chunk(3, kHeadPos) = nan;
  EXPECT_TRUE(throws_math_error(
      [&] { chunk_to_relative(chunk, good, Rot6dLayout::kColumns); }, "chunk row 3"));
  chunk(3, kHeadPos) = 0.0;
  EeVector bad_now = good;
  bad_now.segment<6>(kLeftRot6d).setZero();
  EXPECT_TRUE(throws_math_error(
      [&] { chunk_to_absolute(chunk, bad_now, Rot6dLayout::kColumns); },
      "observation (now): ee_vector: left: rot6d"));
  EXPECT_TRUE(throws_math_error([&] { to_relative_input(bad_now, Rot6dLayout::kRows); },
                                "ee_vector: left: rot6d"));
}

}  // namespace
}  // namespace egomi::math
