// Temporal ensembling of action chunks: see temporal_ensembler.hpp.
#include "policy_gateway/temporal_ensembler.hpp"

#include <cmath>

#include "services/math/math_error.hpp"
#include "services/math/weighted_mean.hpp"

namespace egomi::gateway {
namespace {

using math::EeSample;

}  // namespace

TemporalEnsembler::TemporalEnsembler(EnsemblerOptions options) : options_(options) {
  contributors_.reserve(options_.max_chunks);
  weights_.reserve(options_.max_chunks);
  poses_.reserve(options_.max_chunks);
}

void TemporalEnsembler::add(ActionChunk chunk) {
  if (chunk.samples_W.empty() || chunk.dt_ns <= 0) return;
  chunks_.push_back(std::move(chunk));
  while (chunks_.size() > options_.max_chunks) chunks_.pop_front();
}

EeSample TemporalEnsembler::blend_pair(const EeSample& old_s, const EeSample& new_s) {
  const double a = options_.blend_old_weight;
  EeSample out;
  const auto pair_mean = [&](const Eigen::Isometry3d& o, const Eigen::Isometry3d& n) {
    poses_.assign({o, n});
    weights_.assign({a, 1.0 - a});
    try {
      return math::weighted_se3_mean(poses_, weights_);
    } catch (const math::MathError&) {
      ++degenerate_means_;
      return n;
    }
  };
  out.X_WL = pair_mean(old_s.X_WL, new_s.X_WL);
  out.X_WR = pair_mean(old_s.X_WR, new_s.X_WR);
  out.X_WH = pair_mean(old_s.X_WH, new_s.X_WH);
  out.grip_left = a * old_s.grip_left + (1.0 - a) * new_s.grip_left;
  out.grip_right = a * old_s.grip_right + (1.0 - a) * new_s.grip_right;
  return out;
}

void TemporalEnsembler::drop_past(int64_t t_ns) {
  while (!chunks_.empty()) {
    const ActionChunk& c = chunks_.front();
    const int64_t last_ns = c.t0_ns + static_cast<int64_t>(c.samples_W.size() - 1) * c.dt_ns;
    if (last_ns + c.dt_ns / 2 >= t_ns) break;
    chunks_.pop_front();
  }
}

bool TemporalEnsembler::ensemble(int64_t t_ns, TickResult& out) {
  contributors_.clear();
  int64_t newest_obs_ns = 0;
  for (const ActionChunk& c : chunks_) {
    const int64_t offset_ns = t_ns - c.t0_ns;
    if (offset_ns < -c.dt_ns / 2) continue;
    const int64_t k = (offset_ns + c.dt_ns / 2) / c.dt_ns;
    if (k < 0 || k >= static_cast<int64_t>(c.samples_W.size())) continue;
    contributors_.push_back(&c.samples_W[static_cast<std::size_t>(k)]);
    newest_obs_ns = std::max(newest_obs_ns, c.observation_stamp_ns);
  }
  if (contributors_.empty()) return false;
  out.contributing_chunks = static_cast<int>(contributors_.size());
  out.observation_stamp_ns = newest_obs_ns;
  const EeSample& newest = *contributors_.back();
  if (options_.mode == EnsembleMode::kLatest || contributors_.size() == 1) {
    out.target_W = newest;
    return true;
  }
  if (options_.mode == EnsembleMode::kBlend) {
    EeSample acc = *contributors_.front();
    for (std::size_t i = 1; i < contributors_.size(); ++i) acc = blend_pair(acc, *contributors_[i]);
    out.target_W = acc;
    return true;
  }
  weights_.resize(contributors_.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < contributors_.size(); ++i) {
    weights_[i] = std::exp(-options_.act_m * static_cast<double>(i));
    sum += weights_[i];
  }
  const auto mean_of = [&](Eigen::Isometry3d EeSample::*field) {
    poses_.resize(contributors_.size());
    for (std::size_t i = 0; i < contributors_.size(); ++i) poses_[i] = contributors_[i]->*field;
    try {
      return math::weighted_se3_mean(poses_, weights_);
    } catch (const math::MathError&) {
      ++degenerate_means_;
      return newest.*field;
    }
  };
  out.target_W.X_WL = mean_of(&EeSample::X_WL);
  out.target_W.X_WR = mean_of(&EeSample::X_WR);
  out.target_W.X_WH = mean_of(&EeSample::X_WH);
  double gl = 0.0;
  double gr = 0.0;
  for (std::size_t i = 0; i < contributors_.size(); ++i) {
    gl += weights_[i] * contributors_[i]->grip_left;
    gr += weights_[i] * contributors_[i]->grip_right;
  }
  out.target_W.grip_left = gl / sum;
  out.target_W.grip_right = gr / sum;
  return true;
}

TickResult TemporalEnsembler::tick(int64_t t_ns, const std::optional<EeSample>& measured_W) {
  TickResult out;
  drop_past(t_ns);
  if (ensemble(t_ns, out)) {
    const int64_t dt_ns = chunks_.back().dt_ns;
    const uint64_t degenerate_before = degenerate_means_;
    TickResult next;
    if (ensemble(t_ns + dt_ns, next)) {
      out.twist_W = math::twist_between(out.target_W, next.target_W, static_cast<double>(dt_ns) * 1e-9);
    }
    degenerate_means_ = degenerate_before;  // counted once per tick, for the published target
    out.status = TickStatus::kOk;
    starved_ = false;
    hold_W_.reset();
    last_ = out;
    return out;
  }
  if (!last_) return out;  // kNoTarget before the first chunk
  if (!starved_) {
    starved_ = true;
    starved_since_ns_ = t_ns;
  }
  out = *last_;
  out.contributing_chunks = 0;
  out.twist_W = math::EeTwist{};
  if (static_cast<double>(t_ns - starved_since_ns_) * 1e-9 > options_.hold_after_s) {
    if (!hold_W_) hold_W_ = measured_W ? *measured_W : last_->target_W;
    out.target_W = *hold_W_;
    out.status = TickStatus::kHold;
  } else {
    out.status = TickStatus::kStarved;
  }
  return out;
}

}  // namespace egomi::gateway
