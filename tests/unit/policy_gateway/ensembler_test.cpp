// Temporal ensembling against an offline reference of ACT's formula (tonyzhaozh/act,
// imitate_episodes.py: at step t, all predictions for t, oldest first, w_i = exp(-k i),
// normalized), plus latest-only, LeRobot's f(old, new), starvation, hold, and absolute time.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <cmath>
#include <random>

#include "policy_gateway/temporal_ensembler.hpp"

namespace egomi::gateway {
namespace {

using math::EeSample;
constexpr int64_t kDt = 40'000'000;

Eigen::Matrix3d random_rotation(std::mt19937& rng, double spread_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  std::uniform_real_distribution<double> a(-spread_rad, spread_rad);
  return Eigen::AngleAxisd(a(rng), axis).toRotationMatrix();
}

EeSample random_sample(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  EeSample s;
  for (Eigen::Isometry3d* X : {&s.X_WL, &s.X_WR, &s.X_WH}) {
    X->linear() = random_rotation(rng, 0.6);
    X->translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
  s.grip_left = u(rng) + 0.5;
  s.grip_right = u(rng) + 0.5;
  return s;
}

// Independent chordal mean: SVD projection of the weighted sum.
Eigen::Matrix3d reference_rotation(const std::vector<Eigen::Matrix3d>& Rs, const std::vector<double>& w) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < Rs.size(); ++i) M += w[i] * Rs[i];
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant();
  return svd.matrixU() * D * svd.matrixV().transpose();
}

TEST(EnsemblerTest, ActMatchesOfflineReference) {
  const uint32_t seed = 20261212;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  const int H = 40;
  const int steps = 120;
  const double m = 0.01;
  // chunks[j][k]: the prediction made at step j for step j + k (ACT queries every step).
  std::vector<std::vector<EeSample>> chunks(steps);
  for (auto& c : chunks) {
    for (int k = 0; k < H; ++k) c.push_back(random_sample(rng));
  }
  EnsemblerOptions options;
  options.act_m = m;
  TemporalEnsembler ens(options);
  const int64_t t_start = 1'700'000'000'000'000'000;
  for (int t = 0; t < steps; ++t) {
    ActionChunk c;
    c.t0_ns = t_start + t * kDt;
    c.dt_ns = kDt;
    c.observation_stamp_ns = c.t0_ns;
    c.samples_W = chunks[static_cast<std::size_t>(t)];
    ens.add(c);
    // The tick lands a little off the grid, as a real 25 Hz clock does.
    const TickResult r = ens.tick(t_start + t * kDt + 3'000'000, std::nullopt);
    ASSERT_EQ(r.status, TickStatus::kOk);
    // Reference: predictions for step t from chunks j = max(0, t-H+1) .. t, oldest first.
    std::vector<double> w;
    std::vector<const EeSample*> preds;
    for (int j = std::max(0, t - H + 1); j <= t; ++j) {
      preds.push_back(&chunks[static_cast<std::size_t>(j)][static_cast<std::size_t>(t - j)]);
      w.push_back(std::exp(-m * static_cast<double>(w.size())));
    }
    double sum = 0.0;
    for (double x : w) sum += x;
    for (double& x : w) x /= sum;
    ASSERT_EQ(r.contributing_chunks, static_cast<int>(preds.size()));
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    std::vector<Eigen::Matrix3d> Rs;
    double g = 0.0;
    for (std::size_t i = 0; i < preds.size(); ++i) {
      p += w[i] * preds[i]->X_WR.translation();
      Rs.push_back(preds[i]->X_WR.linear());
      g += w[i] * preds[i]->grip_left;
    }
    EXPECT_LT((r.target_W.X_WR.translation() - p).norm(), 1e-12) << "step " << t;
    EXPECT_LT((r.target_W.X_WR.linear() - reference_rotation(Rs, w)).norm(), 1e-9) << "step " << t;
    EXPECT_NEAR(r.target_W.grip_left, g, 1e-12) << "step " << t;
    EXPECT_NEAR(r.target_W.X_WR.linear().determinant(), 1.0, 1e-12);
  }
  EXPECT_LE(ens.chunk_count(), static_cast<std::size_t>(H));  // past chunks dropped
}

TEST(EnsemblerTest, OldestWeighsMost) {
  EnsemblerOptions options;
  options.act_m = 1.0;
  TemporalEnsembler ens(options);
  for (int i = 0; i < 2; ++i) {
    ActionChunk c;
    c.t0_ns = 0;
    EeSample s;
    s.X_WL.translation().x() = i;  // old: 0, new: 1
    c.samples_W = {s, s};
    ens.add(c);
  }
  const TickResult r = ens.tick(0, std::nullopt);
  EXPECT_NEAR(r.target_W.X_WL.translation().x(), std::exp(-1.0) / (1.0 + std::exp(-1.0)), 1e-12);
}

TEST(EnsemblerTest, RotationsAveragedOnSo3) {
  EnsemblerOptions options;
  options.act_m = 0.0;
  TemporalEnsembler ens(options);
  for (const double yaw : {0.2, 1.2}) {
    ActionChunk c;
    EeSample s;
    s.X_WH.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    c.samples_W = {s};
    ens.add(c);
  }
  const TickResult r = ens.tick(0, std::nullopt);
  const Eigen::AngleAxisd aa(r.target_W.X_WH.linear());
  EXPECT_NEAR(aa.angle(), 0.7, 1e-12);
}

TEST(EnsemblerTest, LatestAndBlendModes) {
  for (const EnsembleMode mode : {EnsembleMode::kLatest, EnsembleMode::kBlend}) {
    EnsemblerOptions options;
    options.mode = mode;
    TemporalEnsembler ens(options);
    for (const double x : {1.0, 2.0, 4.0}) {
      ActionChunk c;
      EeSample s;
      s.X_WR.translation().x() = x;
      s.grip_right = x;
      c.samples_W = {s, s, s};
      ens.add(c);
    }
    const TickResult r = ens.tick(kDt, std::nullopt);
    // blend: f(f(1, 2), 4) with f(o, n) = 0.3 o + 0.7 n.
    const double expected = mode == EnsembleMode::kLatest ? 4.0 : 0.3 * (0.3 * 1 + 0.7 * 2) + 0.7 * 4;
    EXPECT_NEAR(r.target_W.X_WR.translation().x(), expected, 1e-12);
    EXPECT_NEAR(r.target_W.grip_right, expected, 1e-12);
    EXPECT_EQ(r.contributing_chunks, 3);
  }
}

TEST(EnsemblerTest, AbsoluteTimeIndexing) {
  TemporalEnsembler ens(EnsemblerOptions{});
  ActionChunk c;
  c.t0_ns = 1'000 * kDt;
  for (int k = 0; k < 5; ++k) {
    EeSample s;
    s.X_WL.translation().y() = k;
    c.samples_W.push_back(s);
  }
  ens.add(c);
  EXPECT_EQ(ens.tick(999 * kDt, std::nullopt).status, TickStatus::kNoTarget);  // before action 0
  const TickResult r = ens.tick(1'003 * kDt + kDt / 3, std::nullopt);         // nearest is k = 3
  EXPECT_EQ(r.status, TickStatus::kOk);
  EXPECT_DOUBLE_EQ(r.target_W.X_WL.translation().y(), 3.0);
}

TEST(EnsemblerTest, StarvedHoldsLastTargetThenCommandsHold) {
  EnsemblerOptions options;
  options.hold_after_s = 0.1;
  TemporalEnsembler ens(options);
  EXPECT_EQ(ens.tick(0, std::nullopt).status, TickStatus::kNoTarget);
  ActionChunk c;
  EeSample s;
  s.X_WR.translation().z() = 1.0;
  c.samples_W = {s, s};
  ens.add(c);
  EXPECT_EQ(ens.tick(kDt, std::nullopt).status, TickStatus::kOk);
  EeSample measured;
  measured.X_WR.translation().z() = 0.5;
  TickResult r = ens.tick(2 * kDt, measured);
  EXPECT_EQ(r.status, TickStatus::kStarved);
  EXPECT_DOUBLE_EQ(r.target_W.X_WR.translation().z(), 1.0);
  EXPECT_EQ(r.contributing_chunks, 0);
  EXPECT_EQ(ens.chunk_count(), 0U);  // its every action is past: dropped, never executed
  r = ens.tick(5 * kDt, measured);   // 120 ms starved > 100 ms
  EXPECT_EQ(r.status, TickStatus::kHold);
  EXPECT_DOUBLE_EQ(r.target_W.X_WR.translation().z(), 0.5);
  measured.X_WR.translation().z() = 0.7;
  EXPECT_DOUBLE_EQ(ens.tick(6 * kDt, measured).target_W.X_WR.translation().z(), 0.5);  // frozen
  ActionChunk fresh;
  fresh.t0_ns = 7 * kDt;
  fresh.samples_W = {s};
  ens.add(fresh);
  EXPECT_EQ(ens.tick(7 * kDt, measured).status, TickStatus::kOk);
}

TEST(EnsemblerTest, TheTwistIsTheRateOfTheEnsembledTarget) {
  // One chunk: the head yaws at 1.5 rad/s and the left hand rises at 0.2 m/s.
  ActionChunk c;
  for (int k = 0; k < 5; ++k) {
    EeSample s;
    s.X_WH.linear() = math::yaw_rotation(1.5 * 0.04 * k);
    s.X_WL.translation().z() = 0.2 * 0.04 * k;
    c.samples_W.push_back(s);
  }
  TemporalEnsembler ens(EnsemblerOptions{});
  ens.add(c);
  TickResult r = ens.tick(kDt, std::nullopt);
  ASSERT_EQ(r.status, TickStatus::kOk);
  EXPECT_NEAR(r.twist_W.V_W[2][2], 1.5, 1e-9);                     // w_H about z
  EXPECT_NEAR(r.twist_W.V_W[2].head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.twist_W.V_W[0][5], 0.2, 1e-9);                     // v_L along z
  EXPECT_NEAR(r.twist_W.V_W[1].norm(), 0.0, 1e-12);                // the right hand is still
  // The last action: nothing covers the next step, so no rate is claimed.
  r = ens.tick(4 * kDt, std::nullopt);
  ASSERT_EQ(r.status, TickStatus::kOk);
  EXPECT_EQ(r.twist_W.V_W[2].norm(), 0.0);
  // Starved: the held target does not move.
  r = ens.tick(5 * kDt, std::nullopt);
  ASSERT_EQ(r.status, TickStatus::kStarved);
  EXPECT_EQ(r.twist_W.V_W[2].norm(), 0.0);
  EXPECT_EQ(r.twist_W.V_W[0].norm(), 0.0);
}

TEST(EnsemblerTest, DegenerateMeanFallsBackToNewest) {
  EnsemblerOptions options;
  options.act_m = 0.0;
  TemporalEnsembler ens(options);
  for (const double yaw : {0.0, M_PI}) {
    ActionChunk c;
    EeSample s;
    s.X_WL.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    c.samples_W = {s};
    ens.add(c);
  }
  const TickResult r = ens.tick(0, std::nullopt);
  EXPECT_EQ(r.status, TickStatus::kOk);
  EXPECT_GE(ens.degenerate_means(), 1U);
  EXPECT_NEAR(Eigen::AngleAxisd(r.target_W.X_WL.linear()).angle(), M_PI, 1e-9);
}

}  // namespace
}  // namespace egomi::gateway
