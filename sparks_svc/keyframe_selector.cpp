// The SPARKS selection step (keyframe_selector.hpp).
#include "sparks_svc/keyframe_selector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sparks_svc/score_terms.hpp"

namespace egomi::sparks {

KeyframeSelector::KeyframeSelector(const SparksParams& params) : params_(params) {
  const std::string error = validate(params);
  if (!error.empty()) throw std::invalid_argument(error);
  cos_diversity_ = std::cos(params_.diversity_angle_rad());
  delta_sq_ = params_.delta_m * params_.delta_m;
  window_.resize(static_cast<std::size_t>(params_.lookback_L));
  reset();
}

void KeyframeSelector::reset() {
  for (Entry& e : window_) e.step = -1;
  head_ = 0;
  count_ = 0;
  next_step_ = 0;
  last_inserted_ = -1;
  newest_keyframe_ = -1;
  skipped_ = 0;
  have_last_forward_ = false;
}

// Diverse: turned more than alpha * FOV (dot below its cosine) or moved more than delta.
bool KeyframeSelector::diverse_from(const Eigen::Vector3d& f, const Eigen::Vector3d& p,
                                    const Eigen::Vector3d& f_ref, const Eigen::Vector3d& p_ref) const {
  return f.dot(f_ref) < cos_diversity_ || (p - p_ref).squaredNorm() > delta_sq_;
}

int64_t KeyframeSelector::step(const HeadView& view) {
  const int64_t t = next_step_++;
  last_inserted_ = -1;
  if (!view.finite()) {
    ++skipped_;
    window_[static_cast<std::size_t>(t % params_.lookback_L)].step = -1;
    return t;
  }
  const double norm = view.forward_W.norm();
  if (!(norm > 1e-9)) {
    ++skipped_;
    window_[static_cast<std::size_t>(t % params_.lookback_L)].step = -1;
    return t;
  }
  const Eigen::Vector3d f_t = view.forward_W / norm;
  const Eigen::Vector3d& p_t = view.p_WH;

  // 1-3: the best diverse frame of the window t-L .. t-1.
  const int L = params_.lookback_L;
  const double cos_fov = std::cos(params_.fov_rad);
  int best = -1;
  double best_J = -1.0;
  // Candidates: the window's frames newer than the newest keyframe (the memory stays in time
  // order), oldest first so that ties go to the most recent.
  const int64_t oldest = std::max<int64_t>({t - L, newest_keyframe_ + 1, 0});
  for (int64_t tau = oldest; tau < t; ++tau) {
    const int64_t age = t - tau;
    const Entry& e = window_[static_cast<std::size_t>(tau % L)];
    if (e.step != tau) continue;
    const double d = e.forward_W.dot(f_t);
    const double phi = d <= cos_fov ? 1.0 : novelty_phi(std::acos(std::min(d, 1.0)), params_.fov_rad);
    const double J = params_.w_novelty * phi + params_.w_recency * recency_psi(age, L) +
                     params_.w_smoothness * e.rho;
    if (J < best_J) continue;
    if (!diverse_from(e.forward_W, e.p_WH, f_t, p_t)) continue;
    bool ok = true;
    for (int k = 0; k < count_ && ok; ++k) {
      const Keyframe& m = fifo_[static_cast<std::size_t>((head_ + k) % kMaxKeyframesK)];
      ok = diverse_from(e.forward_W, e.p_WH, m.view.forward_W, m.view.p_WH);
    }
    if (!ok) continue;
    best = static_cast<int>(tau % L);
    best_J = J;
  }
  if (best >= 0) {
    const Entry& e = window_[static_cast<std::size_t>(best)];
    Keyframe kf;
    kf.step = e.step;
    kf.score = static_cast<float>(best_J);
    kf.view = HeadView{e.forward_W, e.p_WH, e.q_WH};
    if (count_ == params_.keyframes_K) {  // full: the first to enter leaves
      head_ = (head_ + 1) % kMaxKeyframesK;
      --count_;
    }
    fifo_[static_cast<std::size_t>((head_ + count_) % kMaxKeyframesK)] = kf;
    ++count_;
    last_inserted_ = kf.step;
    newest_keyframe_ = kf.step;
    sort_memory();
  }

  // 4: the current frame enters the window.
  Entry& slot = window_[static_cast<std::size_t>(t % L)];
  slot.step = t;
  slot.forward_W = f_t;
  slot.p_WH = p_t;
  slot.q_WH = view.q_WH;
  const double omega = have_last_forward_ ? unit_angle_rad(last_forward_W_, f_t) : 0.0;
  slot.rho = smoothness_rho(omega, params_.smoothness_scale_rad);
  last_forward_W_ = f_t;
  have_last_forward_ = true;
  return t;
}

void KeyframeSelector::sort_memory() {
  for (int k = 0; k < count_; ++k) sorted_[static_cast<std::size_t>(k)] = fifo_[static_cast<std::size_t>((head_ + k) % kMaxKeyframesK)];
  for (int i = 1; i < count_; ++i) {  // insertion sort of at most 8
    Keyframe x = sorted_[static_cast<std::size_t>(i)];
    int j = i - 1;
    while (j >= 0 && sorted_[static_cast<std::size_t>(j)].step > x.step) {
      sorted_[static_cast<std::size_t>(j + 1)] = sorted_[static_cast<std::size_t>(j)];
      --j;
    }
    sorted_[static_cast<std::size_t>(j + 1)] = x;
  }
}

bool KeyframeSelector::score_of(int64_t tau, const HeadView& current, int64_t now, Score* out) const {
  const int L = params_.lookback_L;
  const int64_t age = now - tau;
  if (tau < 0 || age < 1 || age > L) return false;
  const Entry& e = window_[static_cast<std::size_t>(tau % L)];
  if (e.step != tau || !current.finite()) return false;
  Score s;
  s.novelty = novelty_phi(unit_angle_rad(e.forward_W, current.forward_W.normalized()), params_.fov_rad);
  s.recency = recency_psi(age, L);
  s.smoothness = e.rho;
  s.total = params_.w_novelty * s.novelty + params_.w_recency * s.recency + params_.w_smoothness * s.smoothness;
  *out = s;
  return true;
}

}  // namespace egomi::sparks
