// The evaluation's ground truth and outputs: the visibility criterion against the scene's
// side table (in view when the head looks at it, out of view when it looks at the table),
// decision steps after the look back and up to the pick, recall counting, and SPARKS
// keeping the side table in memory where a fixed window of the last K frames does not.
#include <gtest/gtest.h>

#include "sparks_svc/eval_report.hpp"
#include "sparks_svc/index_episode.hpp"
#include "sparks_svc/memory_eval.hpp"

namespace egomi::sparks {
namespace {

Eigen::Isometry3d looking(double yaw_rad, double pitch_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY())).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1, 0.0, 1.45);
  return X;
}

TEST(SparksEval, TheSideTableIsInViewWhenTheHeadLooksAtItAndNotWhenItLooksAtTheTable) {
  const EvalOptions o;
  // The top of the side table: x -0.3..0.3, y 0.75..1.25, z 0.70 (TabletopScene).
  std::vector<Eigen::Vector3d> top;
  for (double x : {-0.3, 0.0, 0.3}) {
    for (double y : {0.75, 1.0, 1.25}) top.emplace_back(x, y, 0.70);
  }
  const double yaw_to_table = std::atan2(1.0, -0.1);
  EXPECT_DOUBLE_EQ(visible_fraction(top, looking(yaw_to_table, 0.6), o), 1.0);
  EXPECT_DOUBLE_EQ(visible_fraction(top, looking(0.0, 0.65), o), 0.0);
  EXPECT_DOUBLE_EQ(visible_fraction(top, looking(yaw_to_table + M_PI, 0.6), o), 0.0) << "behind the camera";
  const double partial = visible_fraction(top, looking(yaw_to_table - 0.9, 0.6), o);
  EXPECT_GT(partial, 0.0);
  EXPECT_LT(partial, 1.0);
}

TEST(SparksEval, AMemoryEpisodeHasDecisionStepsAfterTheLookBackUpToThePick) {
  const EvalOptions o;
  const MemoryEpisode e = make_memory_episode(3, o);
  ASSERT_GE(e.first_decision, 1);
  ASSERT_GT(e.pick, e.first_decision);
  EXPECT_TRUE(e.shows_table[static_cast<std::size_t>(e.first_decision - 1)]);
  EXPECT_GT(e.decision_steps.size(), 20u);
  for (const int64_t t : e.decision_steps) {
    EXPECT_FALSE(e.shows_table[static_cast<std::size_t>(t)]);
    EXPECT_GE(t, e.first_decision);
    EXPECT_LE(t, e.pick);
  }
  int64_t shown = 0;
  for (const uint8_t b : e.shows_table) shown += b;
  EXPECT_GT(shown, 30) << "the operator holds the look at the side table for about a second";
  EXPECT_EQ(make_memory_episode(3, o).views.size(), e.views.size()) << "deterministic per seed";
}

TEST(SparksEval, RecallCountsDecisionStepsWithATableFrameInMemory) {
  MemoryEpisode e;
  e.shows_table = {1, 1, 0, 0, 0};
  e.first_decision = 2;
  e.pick = 4;
  e.decision_steps = {2, 3, 4};
  // K = 2 rows per step: steps 2 and 4 hold frame 1 (shows the table), step 3 does not.
  const std::vector<int64_t> rows = {-1, -1, 0, -1, 0, 1, 2, -1, 1, 3};
  EXPECT_EQ(count_hits(e, rows, 2), 2);
}

TEST(SparksEval, SparksKeepsTheSideTableWhereTheFixedWindowForgetsIt) {
  EvalOptions o;
  o.episodes = 6;
  o.lookbacks_L = {50};
  const EvalResult r = run_memory_eval(o);
  ASSERT_EQ(r.methods.size(), 3u);
  const MethodResult& sparks = r.methods[0];
  const MethodResult& fixed = r.methods[2];
  EXPECT_EQ(sparks.method, "sparks");
  EXPECT_EQ(fixed.method, "fixed_window");
  EXPECT_GT(sparks.decision_steps, 6 * 20);
  EXPECT_GE(sparks.recall, 0.9);
  EXPECT_LT(fixed.recall, 0.3);
  EXPECT_GT(sparks.recall, r.methods[1].recall) << "uniform stride over 50 frames loses it too";
  const std::string svg = eval_svg(r);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  const auto j = eval_json(r);
  EXPECT_EQ(j["methods"].size(), 3u);
  EXPECT_NE(eval_table(r).find("uniform_stride"), std::string::npos);
}

}  // namespace
}  // namespace egomi::sparks
