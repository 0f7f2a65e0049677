// SPARKS selection: the three terms and their shapes, both diversity thresholds (against the
// memory and against the current frame), one candidate per step, FIFO order and eviction,
// keyframes outliving the window, a still head, skipped NaN poses, the weights, and the
// offline index equal to stepping the selector; the baselines' layout.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "services/math/ee_vector.hpp"
#include "sparks_svc/head_view.hpp"
#include "sparks_svc/index_episode.hpp"
#include "sparks_svc/keyframe_selector.hpp"
#include "sparks_svc/score_terms.hpp"

namespace egomi::sparks {
namespace {

// A head at p looking at yaw (left of +x, rad) and pitch (down, rad), robot axes.
HeadView view(double yaw_rad, double pitch_rad = 0.0, Eigen::Vector3d p = {0.1, 0.0, 1.45}) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY())).toRotationMatrix();
  X.translation() = p;
  return head_view(X);
}

SparksParams params(int L = 20, int K = 3) {
  SparksParams p;
  p.lookback_L = L;
  p.keyframes_K = K;
  return p;
}

std::vector<int64_t> steps_of(const KeyframeSelector& s) {
  std::vector<int64_t> out;
  for (const Keyframe& k : s.keyframes()) out.push_back(k.step);
  return out;
}

TEST(SparksTerms, NoveltyGrowsWithTheAngleAndSaturatesAtOneFov) {
  const double fov = 1.5708;
  EXPECT_DOUBLE_EQ(novelty_phi(0.0, fov), 0.0);
  EXPECT_NEAR(novelty_phi(fov / 2, fov), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(novelty_phi(fov, fov), 1.0);
  EXPECT_DOUBLE_EQ(novelty_phi(3.0, fov), 1.0);
}

TEST(SparksTerms, RecencyIsOneForThePreviousStepAndFallsLinearlyOverTheWindow) {
  EXPECT_DOUBLE_EQ(recency_psi(1, 100), 1.0);
  EXPECT_NEAR(recency_psi(51, 100), 0.5, 1e-12);
  EXPECT_NEAR(recency_psi(100, 100), 0.01, 1e-12);
  EXPECT_GT(recency_psi(10, 100), recency_psi(11, 100));
}

TEST(SparksTerms, SmoothnessIsOneForAStillHeadAndOneOverEAtTheScale) {
  EXPECT_DOUBLE_EQ(smoothness_rho(0.0, 0.02), 1.0);
  EXPECT_NEAR(smoothness_rho(0.02, 0.02), std::exp(-1.0), 1e-12);
  EXPECT_LT(smoothness_rho(0.2, 0.02), 1e-4);
}

TEST(SparksTerms, ScoreOfAWindowFrameIsTheWeightedSumOfTheTerms) {
  SparksParams p = params(10, 2);
  p.w_novelty = 2.0;
  p.w_recency = 0.5;
  p.w_smoothness = 0.25;
  KeyframeSelector s(p);
  s.step(view(0.0));
  s.step(view(0.1));  // moved 0.1 rad since the previous frame
  KeyframeSelector::Score sc;
  const HeadView now = view(0.6);
  ASSERT_TRUE(s.score_of(1, now, 3, &sc));
  EXPECT_NEAR(sc.novelty, 0.5 / p.fov_rad, 1e-9);
  EXPECT_NEAR(sc.recency, 1.0 - 1.0 / 10.0, 1e-12);
  EXPECT_NEAR(sc.smoothness, std::exp(-0.1 / p.smoothness_scale_rad), 1e-9);
  EXPECT_NEAR(sc.total, 2.0 * sc.novelty + 0.5 * sc.recency + 0.25 * sc.smoothness, 1e-12);
  EXPECT_FALSE(s.score_of(2, now, 3, &sc)) << "step 2 is not in the window yet";
}

TEST(SparksHeadView, ForwardIsTheXColumnOfTheHeadRotation) {
  const HeadView v = view(M_PI / 2);  // looking left
  EXPECT_NEAR(v.forward_W.y(), 1.0, 1e-12);
  const HeadView down = view(0.0, M_PI / 2);  // positive pitch looks down
  EXPECT_NEAR(down.forward_W.z(), -1.0, 1e-12);
  math::EeSample sample;
  sample.X_WH.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sample.X_WH.translation() = Eigen::Vector3d(0.1, 0.2, 1.4);
  for (const auto layout : {math::Rot6dLayout::kColumns, math::Rot6dLayout::kRows}) {
    const math::EeVector ee = math::pack_ee(sample, layout);
    const HeadView w = head_view_from_ee(std::span<const double>(ee.data(), 29), layout);
    EXPECT_NEAR((w.forward_W - sample.X_WH.linear().col(0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((w.p_WH - sample.X_WH.translation()).norm(), 0.0, 1e-12);
  }
  std::vector<double> bad(29, 0.0);  // a zero rot6d does not decode
  EXPECT_FALSE(head_view_from_ee(std::span<const double>(bad), math::Rot6dLayout::kColumns).finite());
}

TEST(SparksSelector, AFrameEntersOnlyWhenTurnedMoreThanAlphaTimesFovFromTheCurrentView) {
  SparksParams p = params();
  const double threshold = p.diversity_angle_rad();
  for (const double margin : {-0.01, 0.01}) {
    KeyframeSelector s(p);
    s.step(view(0.0));
    s.step(view(threshold + margin));
    EXPECT_EQ(s.keyframes().size(), margin > 0 ? 1u : 0u) << "margin " << margin;
  }
}

TEST(SparksSelector, AFrameEntersWhenTheHeadMovedMoreThanDeltaWithoutTurning) {
  SparksParams p = params();
  for (const double margin : {-0.01, 0.01}) {
    KeyframeSelector s(p);
    s.step(view(0.0, 0.0, {0.0, 0.0, 1.4}));
    s.step(view(0.0, 0.0, {0.0, p.delta_m + margin, 1.4}));
    EXPECT_EQ(s.keyframes().size(), margin > 0 ? 1u : 0u) << "margin " << margin;
  }
}

TEST(SparksSelector, AFrameCloseToAKeyframeInMemoryDoesNotEnter) {
  KeyframeSelector s(params(50, 4));
  s.step(view(0.0));
  s.step(view(1.0));  // frame 0 enters (diverse from the current view)
  ASSERT_EQ(steps_of(s), (std::vector<int64_t>{0}));
  s.step(view(0.05));  // frame 1 is diverse from the current and from frame 0
  ASSERT_EQ(steps_of(s), (std::vector<int64_t>{0, 1}));
  s.step(view(1.0));  // frame 2 (yaw 0.05) is within alpha*FOV of keyframe 0: never enters
  s.step(view(1.0));
  s.step(view(1.0));
  EXPECT_EQ(steps_of(s), (std::vector<int64_t>{0, 1}));
}

TEST(SparksSelector, AtMostOneFramePerStepAndTheBestScoreWins) {
  SparksParams p = params(50, 4);
  p.w_novelty = 1.0;
  p.w_recency = 0.0;
  p.w_smoothness = 0.0;
  KeyframeSelector s(p);
  s.step(view(0.5));
  s.step(view(0.3));  // within alpha * FOV of frame 0: neither is a candidate yet
  s.step(view(1.5));  // both are diverse now; only the more novel (yaw 0.3) enters
  EXPECT_EQ(steps_of(s), (std::vector<int64_t>{1}));
  EXPECT_EQ(s.last_inserted(), 1);
  s.step(view(1.5));  // frame 0 is within alpha * FOV of keyframe 1: it never enters
  EXPECT_EQ(steps_of(s), (std::vector<int64_t>{1}));
  EXPECT_EQ(s.last_inserted(), -1);
}

TEST(SparksSelector, RecencyWeightPicksTheNewestAndSmoothnessTheStillestDiverseFrame) {
  {
    SparksParams p = params(50, 4);
    p.w_novelty = 0.0;
    p.w_smoothness = 0.0;
    KeyframeSelector s(p);
    s.step(view(0.0));
    s.step(view(0.2));
    s.step(view(0.2));
    s.step(view(2.0));  // frames 0..2 are alike and all diverse now: the newest (2) wins
    EXPECT_EQ(steps_of(s), (std::vector<int64_t>{2}));
  }
  {
    SparksParams p = params(50, 4);
    p.w_novelty = 0.0;
    p.w_recency = 0.0;
    KeyframeSelector s(p);
    s.step(view(0.0));
    s.step(view(0.0));   // 1: still
    s.step(view(0.3));   // 2: fast
    s.step(view(2.0));   // 1 and 2 are diverse; 1 is the still one (frame 0 also still, older)
    ASSERT_EQ(s.keyframes().size(), 1u);
    EXPECT_EQ(s.keyframes()[0].step, 1) << "ties between still frames go to the most recent";
  }
}

TEST(SparksSelector, FifoEvictsTheFirstToEnterAndListsOldestFirst) {
  SparksParams p = params(100, 3);
  p.w_novelty = 0.0;
  p.w_smoothness = 0.0;  // recency only: each step takes the newest diverse frame
  KeyframeSelector s(p);
  // Views 0.0, 0.5, 1.0, ... rad apart: every previous frame is diverse.
  for (int i = 0; i < 6; ++i) s.step(view(0.5 * i));
  // Step i (i >= 1) takes frame i-1: frames 0..4 entered in order, 0 and 1 were evicted.
  EXPECT_EQ(steps_of(s), (std::vector<int64_t>{2, 3, 4}));
  for (std::size_t k = 1; k < s.keyframes().size(); ++k) {
    EXPECT_LT(s.keyframes()[k - 1].step, s.keyframes()[k].step);
  }
}

TEST(SparksSelector, KeyframesStayAfterLeavingTheWindow) {
  KeyframeSelector s(params(10, 2));
  for (int i = 0; i < 5; ++i) s.step(view(1.6));  // the side view
  for (int i = 0; i < 100; ++i) s.step(view(0.0));
  ASSERT_EQ(s.keyframes().size(), 1u);
  EXPECT_EQ(s.keyframes()[0].step, 4) << "the last side-view frame entered after the turn";
  EXPECT_NEAR(s.keyframes()[0].view.forward_W.y(), std::sin(1.6), 1e-9);
}

TEST(SparksSelector, AStillHeadKeepsTheMemoryEmpty) {
  const std::vector<HeadView> views(300, view(0.2, 0.5));
  const std::vector<int64_t> rows = index_episode(views, params(100, 4));
  for (int64_t v : rows) ASSERT_EQ(v, kEmptySlot);
}

TEST(SparksSelector, NonFinitePosesAreSkippedAndCountedWithoutShiftingIndices) {
  KeyframeSelector s(params(50, 4));
  s.step(view(0.0));
  HeadView nan = view(1.0);
  nan.forward_W.x() = std::numeric_limits<double>::quiet_NaN();
  s.step(nan);
  s.step(HeadView::missing());
  EXPECT_EQ(s.skipped_non_finite(), 2u);
  EXPECT_TRUE(s.keyframes().empty());
  EXPECT_EQ(s.step(view(1.0)), 3) << "the step index counts skipped frames";
  EXPECT_EQ(steps_of(s), (std::vector<int64_t>{0})) << "a skipped frame is never a candidate";
  s.step(view(1.0));
  s.step(view(-1.0));
  EXPECT_EQ(steps_of(s), (std::vector<int64_t>{0, 4}));
}

TEST(SparksSelector, RejectsBadParametersWithTheirName) {
  SparksParams p;
  p.keyframes_K = 9;
  EXPECT_THROW({ KeyframeSelector s(p); }, std::invalid_argument);
  EXPECT_NE(validate(p).find("keyframes_K"), std::string::npos);
  p = SparksParams{};
  p.lookback_L = 0;
  EXPECT_NE(validate(p).find("lookback_L"), std::string::npos);
  p = SparksParams{};
  p.w_recency = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(p).find("w_recency"), std::string::npos);
  EXPECT_EQ(validate(SparksParams{}), "");
}

TEST(SparksOffline, IndexEpisodeEqualsSteppingTheSelectorOnARandomStream) {
  const uint32_t seed = 20261213;
  std::mt19937 rng(seed);
  std::normal_distribution<double> turn(0.0, 0.08);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<HeadView> views;
  double yaw = 0.0, pitch = 0.3;
  for (int i = 0; i < 2000; ++i) {
    yaw += turn(rng);
    pitch = std::clamp(pitch + 0.3 * turn(rng), -0.5, 1.0);
    views.push_back(u(rng) < 0.02 ? HeadView::missing() : view(yaw, pitch, {0.1, 0.02 * std::sin(i * 0.01), 1.45}));
  }
  const SparksParams p = params(60, 4);
  uint64_t skipped = 0;
  const std::vector<int64_t> rows = index_episode(views, p, &skipped);
  KeyframeSelector s(p);
  int64_t filled = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    s.step(views[i]);
    const auto kf = s.keyframes();
    for (std::size_t k = 0; k < 4; ++k) {
      const int64_t expected = k < kf.size() ? kf[k].step : kEmptySlot;
      ASSERT_EQ(rows[i * 4 + k], expected) << "seed " << seed << " row " << i << " slot " << k;
      if (expected >= 0) {
        ++filled;
        ASSERT_LT(expected, static_cast<int64_t>(i)) << "causal: keyframes are past frames";
      }
    }
  }
  EXPECT_EQ(skipped, s.skipped_non_finite());
  EXPECT_GT(skipped, 10u);
  EXPECT_GT(filled, 4000) << "a moving head fills the memory";
}

TEST(SparksBaselines, FixedWindowAndUniformStrideRowsAreOldestFirstWithEmptySlotsLast) {
  const std::vector<int64_t> fixed = index_fixed_window(10, 3);
  EXPECT_EQ(std::vector<int64_t>(fixed.begin(), fixed.begin() + 3), (std::vector<int64_t>{-1, -1, -1}));
  EXPECT_EQ(std::vector<int64_t>(fixed.begin() + 6, fixed.begin() + 9), (std::vector<int64_t>{0, 1, -1}));
  EXPECT_EQ(std::vector<int64_t>(fixed.begin() + 27, fixed.end()), (std::vector<int64_t>{6, 7, 8}));
  const std::vector<int64_t> stride = index_uniform_stride(200, 4, 100);
  EXPECT_EQ(std::vector<int64_t>(stride.begin() + 150 * 4, stride.begin() + 151 * 4),
            (std::vector<int64_t>{50, 75, 100, 125}));
}

}  // namespace
}  // namespace egomi::sparks
