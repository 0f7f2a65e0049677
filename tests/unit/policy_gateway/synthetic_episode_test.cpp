// The replay server's built-in synthetic demonstration: the hands are exactly the circles they
// always were (the demo's hand tracking figures depend on it), and the head moves like a
// person's: about a neck pivot (the eyes translate), up to about 2 rad/s and no faster,
// smoothly, looking left, right, down and up, and closing its loop on the first frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "policy_gateway/episode.hpp"
#include "services/math/head_pivot.hpp"

namespace egomi::gateway {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Eigen::Vector3d kNominalPivot_W(0.0, 0.0, 1.38);

// The hands and grips of frame i as the synthetic demonstration has always made them (the
// demo source's motion): 8 cm circles with a 4 s period, grippers in antiphase.
math::EeSample previous_hands(int i, double fps) {
  const double phase = 2.0 * M_PI * (i / fps) / 4.0;
  const double radius_m = 0.08;
  math::EeSample s;
  s.X_WL.translation() = Eigen::Vector3d(0.45, 0.25 + radius_m * std::cos(phase), 0.9 + radius_m * std::sin(phase));
  s.X_WR.translation() = Eigen::Vector3d(0.45, -0.25 + radius_m * std::cos(phase), 0.9 - radius_m * std::sin(phase));
  s.X_WL.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.X_WR.linear() = s.X_WL.linear();
  s.grip_left = 0.5 + 0.5 * std::sin(phase);
  s.grip_right = 0.5 - 0.5 * std::sin(phase);
  return s;
}

std::vector<Eigen::Isometry3d> heads(const Episode& e) {
  std::vector<Eigen::Isometry3d> out;
  for (std::size_t i = 0; i < e.size(); ++i) out.push_back(math::unpack_ee(e.frame(i), e.layout()).X_WH);
  return out;
}

double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// Angular speed between consecutive frames (rad/s), the last one across the loop to frame 0.
std::vector<double> angular_speeds(const std::vector<Eigen::Isometry3d>& h, double fps) {
  std::vector<double> w;
  for (std::size_t i = 0; i < h.size(); ++i) w.push_back(angle_between(h[i], h[(i + 1) % h.size()]) * fps);
  return w;
}

TEST(SyntheticEpisode, HandsAndGripsAreTheCirclesTheyWere) {
  for (const auto layout : {math::Rot6dLayout::kColumns, math::Rot6dLayout::kRows}) {
    const Episode e = Episode::synthetic(layout);
    ASSERT_EQ(e.size(), 500U);
    EXPECT_EQ(e.fps(), 25.0);
    for (std::size_t i = 0; i < e.size(); ++i) {
      const math::EeVector expected = math::pack_ee(previous_hands(static_cast<int>(i), 25.0), layout);
      // Indices 0-19: left rot6d, position, grip, right rot6d, position, grip.
      ASSERT_EQ((e.frame(i).head<20>() - expected.head<20>()).cwiseAbs().maxCoeff(), 0.0) << "frame " << i;
    }
  }
}

TEST(SyntheticEpisode, HeadPeaksAtAboutTwoRadiansPerSecondAndNoFaster) {
  const Episode e = Episode::synthetic();
  const std::vector<double> w = angular_speeds(heads(e), e.fps());
  const double peak = *std::max_element(w.begin(), w.end());
  EXPECT_GE(peak, 1.8);
  EXPECT_LE(peak, 2.1);
  // Slower moves too: a local maximum of the speed well below the peak.
  bool slow_move = false;
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {
    slow_move = slow_move || (w[i] > 0.3 && w[i] < 1.3 && w[i] >= w[i - 1] && w[i] >= w[i + 1]);
  }
  EXPECT_TRUE(slow_move);
}

TEST(SyntheticEpisode, HeadIsSmoothAndLoopsOntoItsFirstFrame) {
  const Episode e = Episode::synthetic();
  const auto h = heads(e);
  const std::vector<double> w = angular_speeds(h, e.fps());
  for (std::size_t i = 0; i < w.size(); ++i) {
    // Minimum-jerk moves of at most 2 rad/s change speed by well under 0.3 rad/s in a frame.
    EXPECT_LT(std::abs(w[(i + 1) % w.size()] - w[i]), 0.3) << "frame " << i;
  }
  EXPECT_LT(angle_between(h.front(), h.back()), 1e-6);
  EXPECT_LT((h.front().translation() - h.back().translation()).norm(), 1e-6);
}

TEST(SyntheticEpisode, HeadLooksLeftRightDownAndUpFromRestAtTheTable) {
  const Episode e = Episode::synthetic();
  const auto h = heads(e);
  const math::HeadAngles rest = math::head_angles(h.front().linear());
  EXPECT_NEAR(rest.yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(rest.pitch_rad, 30.0 * kDeg, 1e-9);
  double yaw_max = 0, yaw_min = 0, pitch_max = 0, pitch_min = 0, roll_max = 0;
  int at_the_table = 0;
  for (const auto& X : h) {
    const math::HeadAngles a = math::head_angles(X.linear());
    yaw_max = std::max(yaw_max, a.yaw_rad);
    yaw_min = std::min(yaw_min, a.yaw_rad);
    pitch_max = std::max(pitch_max, a.pitch_rad);
    pitch_min = std::min(pitch_min, a.pitch_rad);
    roll_max = std::max(roll_max, std::abs(a.roll_rad));
    at_the_table += a.pitch_rad > 20.0 * kDeg;
  }
  EXPECT_GE(yaw_max, 85.0 * kDeg) << "looks left to the side";
  EXPECT_LE(yaw_max, 95.0 * kDeg);
  EXPECT_LE(yaw_min, -40.0 * kDeg) << "looks right";
  EXPECT_GE(pitch_max, 30.0 * kDeg) << "looks down at the table";
  EXPECT_LE(pitch_max, 50.0 * kDeg);
  EXPECT_LE(pitch_min, -5.0 * kDeg) << "looks up above the horizon";
  EXPECT_LE(roll_max, 10.0 * kDeg);
  EXPECT_GT(at_the_table, static_cast<int>(h.size()) / 2) << "most of the time at the table";
}

TEST(SyntheticEpisode, HeadTurnsAboutANeckPivotSoTheEyesTranslate) {
  const Episode e = Episode::synthetic();
  const auto h = heads(e);
  double eye_travel_m = 0;
  for (const auto& X : h) {
    const Eigen::Vector3d p_WP = math::neck_pivot_W(X);
    EXPECT_LT((p_WP - kNominalPivot_W).norm(), 0.05) << "the pivot leans at most 5 cm";
    const double eye_to_pivot_m = (X.translation() - p_WP).norm();
    EXPECT_GE(eye_to_pivot_m, 0.09);
    EXPECT_LE(eye_to_pivot_m, 0.115);
    eye_travel_m = std::max(eye_travel_m, (X.translation() - h.front().translation()).norm());
  }
  // A pure rotation about the eye would keep it within the pivot's 5 cm lean.
  EXPECT_GT(eye_travel_m, 0.1);
}

}  // namespace
}  // namespace egomi::gateway
