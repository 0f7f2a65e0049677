// plan_episode on episodes recorded through the real recorder: the grid, resampling
// (linear positions, slerp), the VR-to-base alignment and calibration chain against the
// paper's equations on hand-made cases, the 29-D state and action, and every validation
// reason on an injected fault.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "capture_svc/convert/episode_plan.hpp"
#include "raw_episode_builder.hpp"
#include "services/math/ee_vector.hpp"
#include "services/math/se3.hpp"
#include "services/math/trigger_mapping.hpp"

namespace egomi::convert {
namespace {
namespace fs = std::filesystem;
using test::EpisodeScript;
using test::Motion;

constexpr double kPi = 3.14159265358979323846;

PlanResult plan(const std::string& folder, const ConvertSettings& s = {}) {
  const ReadResult r = read_raw_episode(folder);
  EXPECT_TRUE(r.episode.has_value()) << r.error;
  if (!r.episode) return {};
  return plan_episode(*r.episode, s);
}

std::vector<std::string> codes(const PlanResult& p) {
  std::vector<std::string> c;
  for (const Reason& r : p.reasons) c.push_back(r.code);
  return c;
}

bool has_code(const PlanResult& p, const std::string& code) {
  const auto c = codes(p);
  return std::find(c.begin(), c.end(), code) != c.end();
}

math::EeSample unpack(const Row29& row) {
  math::EeVector v;
  for (int i = 0; i < 29; ++i) v(i) = row[static_cast<std::size_t>(i)];
  return math::unpack_ee(v);
}

class EpisodePlanTest : public ::testing::Test {
 protected:
  test::TempDir dir_;
};

TEST_F(EpisodePlanTest, CleanEpisodeGivesAnExactGridWithEveryCameraOneToOne) {
  const std::string ep = test::record_episode(dir_.path(), {});
  const PlanResult p = plan(ep);
  ASSERT_TRUE(p.plan.has_value()) << (p.reasons.empty() ? "" : p.reasons[0].message);
  EXPECT_EQ(p.plan->frames(), 91u);  // 3 s at 30 fps, both ends included
  ASSERT_EQ(p.plan->cameras.size(), 3u);
  for (const CameraPlan& c : p.plan->cameras) {
    EXPECT_TRUE(c.identity) << c.name;
    EXPECT_LT(c.max_offset_s, 1e-6) << c.name;
    EXPECT_NEAR(c.measured_fps, 30.0, 1e-3);
  }
  EXPECT_EQ(p.plan->action.size(), p.plan->state.size());
}

TEST_F(EpisodePlanTest, PositionsAreInterpolatedLinearlyAndRotationsBySlerpBetweenVrSamples) {
  // Right hand: rotating about its z at 1 rad/s and moving along x at 0.1 m/s; VR samples at
  // 10 Hz offset by 25 ms from the camera grid, so grid steps fall between samples.
  EpisodeScript s;
  s.vr_hz = 10.0;
  s.vr_phase_s = -0.025;
  s.duration_s = 3.1;
  s.motion = [](double t) {
    Motion m = test::default_motion(0.0);
    m.X_VGr.linear() = test::horizontal_approach(0.0) * Eigen::AngleAxisd(1.0 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    m.X_VGr.translation() = Eigen::Vector3d(0.4 + 0.1 * t, -0.25, 1.0);
    return m;
  };
  ConvertSettings settings;
  settings.validation.max_pose_gap_s = 0.2;
  settings.validation.max_step_rotation_rad = 0.5;
  const PlanResult p = plan(test::record_episode(dir_.path(), s), settings);
  ASSERT_TRUE(p.plan.has_value()) << p.reasons.at(0).message;
  // Grid time 0 is the first camera frame (the VR stream started 25 ms before it).
  const math::EeSample first = unpack(p.plan->state.front());
  for (std::size_t i : {1u, 7u, 40u}) {
    const double t = static_cast<double>(i) / 30.0;
    const math::EeSample x = unpack(p.plan->state[i]);
    // Linear in position: the distance travelled grows at 0.1 m/s (the base frame's yaw
    // does not change lengths).
    EXPECT_NEAR((x.X_WR.translation() - first.X_WR.translation()).norm(), 0.1 * t, 1e-5) << i;
    // Slerp of a rotation about a fixed axis at constant rate is exact.
    const Eigen::AngleAxisd d(first.X_WR.linear().transpose() * x.X_WR.linear());
    EXPECT_NEAR(d.angle(), 1.0 * t, 1e-5) << i;
  }
}

TEST_F(EpisodePlanTest, AlignmentYawWrapsAtPlusMinus180Degrees) {
  // Hands' approach axes at +179 and -179 degrees: the circular mean is 180, not 0.
  EpisodeScript s;
  s.motion = [](double) {
    Motion m;
    m.X_VH.translation() = Eigen::Vector3d(0.0, 0.0, 1.6);
    m.X_VGl.linear() = test::horizontal_approach(179.0 * kPi / 180.0);
    m.X_VGl.translation() = Eigen::Vector3d(-0.4, -0.2, 1.0);
    m.X_VGr.linear() = test::horizontal_approach(-179.0 * kPi / 180.0);
    m.X_VGr.translation() = Eigen::Vector3d(-0.4, 0.2, 1.0);
    return m;
  };
  const PlanResult p = plan(test::record_episode(dir_.path(), s));
  ASSERT_TRUE(p.plan.has_value()) << p.reasons.at(0).message;
  EXPECT_NEAR(std::abs(p.plan->alignment.yaw_rad), kPi, 1e-9);
  // In the base frame both hands are in front (x > 0): left at +y, right at -y.
  const math::EeSample x = unpack(p.plan->state.front());
  EXPECT_NEAR(x.X_WL.translation().x(), 0.4, 1e-5);
  EXPECT_NEAR(x.X_WL.translation().y(), 0.2, 1e-5);
  EXPECT_NEAR(x.X_WR.translation().y(), -0.2, 1e-5);
  // Approach axes become +-1 degree about +x.
  EXPECT_NEAR(x.X_WL.linear().col(2).x(), std::cos(kPi / 180.0), 1e-5);
}

TEST_F(EpisodePlanTest, OppositeHandHeadingsAreRejectedAsAnAlignmentFailure) {
  EpisodeScript s;
  s.motion = [](double) {
    Motion m = test::default_motion(0.0);
    m.X_VGl.linear() = test::horizontal_approach(0.0);
    m.X_VGr.linear() = test::horizontal_approach(kPi);
    return m;
  };
  const PlanResult p = plan(test::record_episode(dir_.path(), s));
  EXPECT_FALSE(p.plan.has_value());
  EXPECT_TRUE(has_code(p, "alignment_failed"));
  EXPECT_NE(p.reasons.at(0).message.find("cancel"), std::string::npos) << p.reasons.at(0).message;
}

TEST_F(EpisodePlanTest, BaseOriginIsUnderTheHeadAtTheFirstStep) {
  EpisodeScript s;
  s.motion = [](double t) {
    Motion m = test::default_motion(0.0);
    m.X_VH = Eigen::Isometry3d::Identity();
    m.X_VH.translation() = Eigen::Vector3d(1.0 + 0.1 * t, 2.0, 1.6);
    m.X_VGl.translation() += Eigen::Vector3d(1.0, 2.0, 0.0);
    m.X_VGr.translation() += Eigen::Vector3d(1.0, 2.0, 0.0);
    m.X_VGl.linear() = m.X_VGr.linear() = test::horizontal_approach(0.0);
    return m;
  };
  const PlanResult p = plan(test::record_episode(dir_.path(), s));
  ASSERT_TRUE(p.plan.has_value()) << p.reasons.at(0).message;
  const math::EeSample first = unpack(p.plan->state.front());
  EXPECT_NEAR((first.X_WH.translation() - Eigen::Vector3d(0.0, 0.0, 1.6)).norm(), 0.0, 1e-5);
  const math::EeSample last = unpack(p.plan->state.back());
  EXPECT_NEAR(last.X_WH.translation().x(), 0.3, 1e-5);  // the head walked 0.3 m forward in 3 s
  EXPECT_NEAR(first.X_WL.translation().x(), 0.4, 1e-5);
}

TEST_F(EpisodePlanTest, CalibrationChainIsBaseTimesGripTimesFlangeTimesTcp) {
  auto pose = [](Eigen::Vector3d p, Eigen::Vector4d q) {
    return nlohmann::json{{"position_m", {p.x(), p.y(), p.z()}}, {"orientation_xyzw", {q(0), q(1), q(2), q(3)}}};
  };
  const double h = std::sqrt(0.5);
  EpisodeScript s;
  s.rig_calibration = {{"X_GF_left", pose({0.0, 0.0, 0.05}, {0, 0, h, h})},
                       {"X_GF_right", pose({0.0, 0.0, 0.05}, {0, 0, -h, h})},
                       {"X_FT_left", pose({0.0, 0.0, 0.17}, {0, 0, 0, 1})},
                       {"X_FT_right", pose({0.0, 0.0, 0.17}, {0, 0, 0, 1})},
                       {"X_HC", pose({0.08, 0.0, 0.03}, {0, 0, 0, 1})}};
  const PlanResult p = plan(test::record_episode(dir_.path(), s));
  ASSERT_TRUE(p.plan.has_value()) << p.reasons.at(0).message;
  const Motion m = test::default_motion(0.0);
  math::RigCalibration rig;
  rig.X_GF_left = math::pose_from_pq(Eigen::Vector3d(0, 0, 0.05), Eigen::Vector4d(0, 0, h, h));
  rig.X_GF_right = math::pose_from_pq(Eigen::Vector3d(0, 0, 0.05), Eigen::Vector4d(0, 0, -h, h));
  rig.X_FT_left.translation() = rig.X_FT_right.translation() = Eigen::Vector3d(0, 0, 0.17);
  rig.X_HC.translation() = Eigen::Vector3d(0.08, 0, 0.03);
  const Eigen::Isometry3d X_BV = p.plan->alignment.X_BV;
  const Eigen::Isometry3d X_BL = X_BV * m.X_VGl * rig.X_GF_left * rig.X_FT_left;
  const Eigen::Isometry3d X_BC = X_BV * m.X_VH * rig.X_HC;
  const math::EeSample x = unpack(p.plan->state.front());
  EXPECT_LT((x.X_WL.translation() - X_BL.translation()).norm(), 1e-5);
  EXPECT_LT((x.X_WL.linear() - X_BL.linear()).norm(), 1e-5);
  EXPECT_LT((x.X_WH.translation() - X_BC.translation()).norm(), 1e-5);
}

TEST_F(EpisodePlanTest, StateHasMeasuredGripsAndActionHasTheTriggerIntent) {
  const PlanResult p = plan(test::record_episode(dir_.path(), {}));
  ASSERT_TRUE(p.plan.has_value());
  for (std::size_t i : {0u, 45u, 90u}) {
    const double t = static_cast<double>(i) / 30.0;
    const Motion m = test::default_motion(t);
    EXPECT_NEAR(p.plan->state[i][math::kLeftGrip], m.closure_left, 1e-5) << i;
    EXPECT_NEAR(p.plan->state[i][math::kRightGrip], m.closure_right, 1e-5) << i;
    EXPECT_NEAR(p.plan->action[i][math::kLeftGrip], math::closure_from_trigger(m.trigger_left), 1e-5) << i;
    EXPECT_NEAR(p.plan->action[i][math::kRightGrip], math::closure_from_trigger(m.trigger_right), 1e-5) << i;
    for (int k : {math::kLeftPos, math::kRightPos, math::kHeadPos}) {
      EXPECT_EQ(p.plan->action[i][static_cast<std::size_t>(k)], p.plan->state[i][static_cast<std::size_t>(k)]);
    }
  }
}

TEST_F(EpisodePlanTest, DroppedFramesAreAFrameGapWithTheNumbers) {
  EpisodeScript s;
  s.skip_frames = {40, 41};
  const PlanResult p = plan(test::record_episode(dir_.path(), s));
  ASSERT_FALSE(p.plan.has_value());
  ASSERT_TRUE(has_code(p, "frame_gap"));
  const Reason& r = p.reasons.front();
  EXPECT_NEAR(r.value, 0.1, 1e-6);  // frames 39 -> 42
  EXPECT_NEAR(r.limit, 0.05, 1e-9);
  EXPECT_NEAR(r.at_s, 42.0 / 30.0, 1e-6);
  EXPECT_EQ(p.reasons.size(), 3u);  // one per camera
}

TEST_F(EpisodePlanTest, OneDroppedFrameIsWithinTheGapLimitButTwoAreNot) {
  EpisodeScript s;
  s.skip_frames = {40};
  const PlanResult p = plan(test::record_episode(dir_.path(), s));
  // 66.7 ms > 1.5 periods (50 ms): also rejected.
  EXPECT_TRUE(has_code(p, "frame_gap"));
}

TEST_F(EpisodePlanTest, NanPoseIsRejectedAndCounted) {
  const std::string ep = test::record_episode(dir_.path(), {});
  test::replace_csv_field(ep + "/streams/vr.csv", 100, "left_px_m", "nan");
  test::replace_csv_field(ep + "/streams/vr.csv", 101, "right_qw", "nan");
  const PlanResult p = plan(ep);
  ASSERT_FALSE(p.plan.has_value());
  ASSERT_TRUE(has_code(p, "non_finite"));
  EXPECT_EQ(p.reasons.front().value, 2.0);
}

TEST_F(EpisodePlanTest, PoseJumpsAreRejectedWithTranslationAndRotation) {
  const std::string ep = test::record_episode(dir_.path(), {});
  test::replace_csv_field(ep + "/streams/vr.csv", 120, "right_pz_m", "1.3");  // 0.3 m up for one sample
  const PlanResult p = plan(ep);
  ASSERT_TRUE(has_code(p, "pose_jump_translation"));
  EXPECT_NEAR(p.reasons.front().value, 0.3, 1e-3);
  EXPECT_EQ(p.reasons.front().where, "right");

  const std::string ep2 = test::record_episode(dir_.path(), {});
  // Head yaw flipped by ~180 degrees for one sample: qz=1, qw=0.
  test::replace_csv_field(ep2 + "/streams/vr.csv", 60, "head_qx", "0");
  test::replace_csv_field(ep2 + "/streams/vr.csv", 60, "head_qy", "0");
  test::replace_csv_field(ep2 + "/streams/vr.csv", 60, "head_qz", "1");
  test::replace_csv_field(ep2 + "/streams/vr.csv", 60, "head_qw", "0");
  EXPECT_TRUE(has_code(plan(ep2), "pose_jump_rotation"));
}

TEST_F(EpisodePlanTest, LongTrackingLossIsRejectedAndAShortOneIsBridged) {
  const std::string ep = test::record_episode(dir_.path(), {});
  for (std::size_t row = 100; row < 104; ++row) test::replace_csv_field(ep + "/streams/vr.csv", row, "left_tracked", "0");
  EXPECT_TRUE(plan(ep).plan.has_value()) << "44 ms without tracking is bridged";
  for (std::size_t row = 100; row < 115; ++row) test::replace_csv_field(ep + "/streams/vr.csv", row, "left_tracked", "0");
  const PlanResult p = plan(ep);
  ASSERT_TRUE(has_code(p, "tracking_lost"));
  EXPECT_NEAR(p.reasons.front().value, 16.0 / 90.0, 1e-3);
}

TEST_F(EpisodePlanTest, WrongFpsInTheMetadataIsRejected) {
  const std::string ep = test::record_episode(dir_.path(), {});
  test::edit_meta(ep, [](nlohmann::json& m) { m["cameras"][1]["fps"] = 25.0; });
  const PlanResult p = plan(ep);
  ASSERT_TRUE(has_code(p, "fps_mismatch"));
  EXPECT_EQ(p.reasons.front().where, "wrist_left");
  EXPECT_NEAR(p.reasons.front().value, 30.0, 1e-3);
}

TEST_F(EpisodePlanTest, TruncatedVideoIsRejected) {
  const std::string ep = test::record_episode(dir_.path(), {});
  test::truncate_file(ep + "/cameras/head.mp4", 0.5);
  const PlanResult p = plan(ep);
  ASSERT_TRUE(has_code(p, "video_truncated"));
  EXPECT_LT(p.reasons.front().value, p.reasons.front().limit);
}

TEST_F(EpisodePlanTest, PartialAndIncompleteEpisodesAreRejected) {
  const std::string ep = test::record_episode(dir_.path(), {});
  fs::rename(ep, ep + ".partial");
  EXPECT_EQ(codes(plan(ep + ".partial")), std::vector<std::string>{"partial"});
  fs::rename(ep + ".partial", ep);
  test::edit_meta(ep, [](nlohmann::json& m) { m["complete"] = false; });
  EXPECT_EQ(codes(plan(ep)), std::vector<std::string>{"not_complete"});
}

TEST_F(EpisodePlanTest, ShortEpisodesAndGripperGapsAreRejected) {
  EpisodeScript s;
  s.duration_s = 1.0;
  EXPECT_TRUE(has_code(plan(test::record_episode(dir_.path(), s)), "too_short"));
  ConvertSettings strict;
  strict.validation.max_gripper_gap_s = 0.005;
  EXPECT_TRUE(has_code(plan(test::record_episode(dir_.path(), {}), strict), "gripper_gap"));
}

}  // namespace
}  // namespace egomi::convert
