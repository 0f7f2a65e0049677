// The scripted operator: deterministic per seed, smooth (no pose jumps a human could not
// make), a head that turns about its neck pivot no faster than a person's quick look, and
// doing the task: the hand is at the can when its trigger closes while the head looks down at
// it, the memory task looks 90 degrees left at the side can first and picks the can of its
// colour.
#include "capture_svc/synth/operator_script.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "services/math/head_pivot.hpp"

namespace egomi::capture {
namespace {

constexpr double kDt = 1.0 / 90.0;
constexpr double kDeg = M_PI / 180.0;

double yaw_of(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d x = X.linear().col(0);
  return std::atan2(x.y(), x.x());
}

TEST(OperatorScript, TheSameSeedGivesTheSameEpisodeAndAnotherSeedAnother) {
  for (auto task : {SynthTask::kTabletopTransfer, SynthTask::kMemory}) {
    const OperatorScript a(task, 7), b(task, 7), c(task, 8);
    ASSERT_EQ(a.duration_s(), b.duration_s());
    EXPECT_NE(a.duration_s(), c.duration_s());
    for (double t = 0; t < a.duration_s(); t += 0.37) {
      EXPECT_TRUE(a.sample(t).X_WR.isApprox(b.sample(t).X_WR, 0.0));
      EXPECT_EQ(a.sample(t).trigger_left, b.sample(t).trigger_left);
    }
  }
}

TEST(OperatorScript, MotionIsSmoothAtNinetyHertz) {
  for (auto task : {SynthTask::kTabletopTransfer, SynthTask::kMemory}) {
    const OperatorScript s(task, 3);
    OperatorSample prev = s.sample(0);
    for (double t = kDt; t <= s.duration_s(); t += kDt) {
      const OperatorSample now = s.sample(t);
      for (auto [p, q] : {std::pair{prev.X_WR, now.X_WR}, {prev.X_WL, now.X_WL}, {prev.X_WH, now.X_WH}}) {
        ASSERT_LT((q.translation() - p.translation()).norm() / kDt, 1.5) << task_name(task) << " t=" << t;
        ASSERT_LT(Eigen::AngleAxisd(p.linear().transpose() * q.linear()).angle() / kDt, 4.0)
            << task_name(task) << " t=" << t;
      }
      prev = now;
    }
  }
}

// The largest head angular speed between samples kDt apart (rad/s).
double max_head_speed(const OperatorScript& s) {
  double peak = 0;
  for (double t = kDt; t <= s.duration_s(); t += kDt) {
    const Eigen::Matrix3d R = s.sample(t - kDt).X_WH.linear().transpose() * s.sample(t).X_WH.linear();
    peak = std::max(peak, Eigen::AngleAxisd(R).angle() / kDt);
  }
  return peak;
}

// Angle between the head camera's optical axis and the direction from the eye to p_WT.
double off_axis_rad(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& p_WT) {
  const Eigen::Vector3d d = (p_WT - X_WH.translation()).normalized();
  return std::acos(std::clamp(d.dot(X_WH.linear().col(0)), -1.0, 1.0));
}

TEST(OperatorScript, HeadTurnsAboutTheNeckPivotNoFasterThanAQuickLook) {
  for (auto task : {SynthTask::kTabletopTransfer, SynthTask::kMemory}) {
    for (uint32_t seed = 1; seed <= 6; ++seed) {
      const OperatorScript s(task, seed);
      double eye_travel_m = 0;
      for (double t = 0; t <= s.duration_s(); t += kDt) {
        const Eigen::Isometry3d X_WH = s.sample(t).X_WH;
        ASSERT_LT((math::neck_pivot_W(X_WH) - s.scene().neck_pivot_W).norm(), 1e-9) << task_name(task) << " t=" << t;
        eye_travel_m = std::max(eye_travel_m, (X_WH.translation() - s.sample(0).X_WH.translation()).norm());
      }
      EXPECT_GT(eye_travel_m, 0.03) << task_name(task) << ": the eyes move as the head turns";
      EXPECT_LE(max_head_speed(s), 2.1) << task_name(task) << " seed " << seed;
    }
  }
}

// The right hand's position when its trigger first passes 0.5.
Eigen::Vector3d right_grasp_position(const OperatorScript& s) {
  for (double t = 0; t <= s.duration_s(); t += kDt) {
    if (s.sample(t).trigger_right > 0.5) return s.sample(t).X_WR.translation();
  }
  return Eigen::Vector3d::Constant(1e9);
}

// The head when the right trigger first passes 0.5.
Eigen::Isometry3d head_at_grasp(const OperatorScript& s) {
  for (double t = 0; t <= s.duration_s(); t += kDt) {
    if (s.sample(t).trigger_right > 0.5) return s.sample(t).X_WH;
  }
  return Eigen::Isometry3d::Identity();
}

TEST(OperatorScript, TransferGraspsTheCanThenHandsItOver) {
  const OperatorScript s(SynthTask::kTabletopTransfer, 11);
  const Eigen::Vector3d can = s.scene().cans_W[0];
  EXPECT_LT((right_grasp_position(s) - can).head<2>().norm(), 0.01);
  const Eigen::Isometry3d head = head_at_grasp(s);
  EXPECT_LT(off_axis_rad(head, right_grasp_position(s)), 5.0 * kDeg) << "it looks at the can it grasps";
  EXPECT_GT(math::head_angles(head.linear()).pitch_rad, 40.0 * kDeg) << "down at the table";
  // At some instant both triggers are closed (the hand-over), and at the end both are open.
  bool both = false;
  for (double t = 0; t <= s.duration_s(); t += kDt) {
    both = both || (s.sample(t).trigger_left > 0.9 && s.sample(t).trigger_right > 0.9);
  }
  EXPECT_TRUE(both);
  EXPECT_LT(s.sample(s.duration_s()).trigger_left, 0.1);
  EXPECT_FALSE(s.prompt().empty());
}

TEST(OperatorScript, MemoryLooksLeftFirstAndPicksTheMatchingCan) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const OperatorScript s(SynthTask::kMemory, seed);
    double max_yaw = 0;
    double t_max_yaw = 0;
    for (double t = 0; t <= s.duration_s(); t += kDt) {
      const double y = yaw_of(s.sample(t).X_WH);
      if (y > max_yaw) {
        max_yaw = y;
        t_max_yaw = t;
      }
    }
    EXPECT_NEAR(max_yaw, 90.0 * kDeg, 5.0 * kDeg) << "the head turns left to the side table";
    const auto& sc = s.scene();
    EXPECT_LT(off_axis_rad(s.sample(t_max_yaw).X_WH, sc.side_can_W), 10.0 * kDeg) << "the side can is in view";
    const double peak = max_head_speed(s);
    EXPECT_GE(peak, 1.8) << "seed " << seed << ": the look left is a quick one";
    EXPECT_LE(peak, 2.1) << "seed " << seed;
    const auto it = std::find(sc.can_colours.begin(), sc.can_colours.end(), sc.side_can_colour);
    ASSERT_NE(it, sc.can_colours.end());
    const Eigen::Vector3d can = sc.cans_W[static_cast<std::size_t>(it - sc.can_colours.begin())];
    EXPECT_LT((right_grasp_position(s) - can).head<2>().norm(), 0.01) << "seed " << seed;
    double t_grasp = 0;
    for (double t = 0; t <= s.duration_s(); t += kDt) {
      if (s.sample(t).trigger_right > 0.5) {
        t_grasp = t;
        break;
      }
    }
    EXPECT_LT(t_max_yaw, t_grasp) << "it looks before it picks";
  }
}

}  // namespace
}  // namespace egomi::capture
