// Tracked-sample pose interpolation and the per-body smoothness and gap measures.
#include "capture_svc/convert/pose_track.hpp"

#include <algorithm>

namespace egomi::convert {
namespace {

// Index i such that stamps[i] <= t < stamps[i + 1], starting the search at hint.
std::size_t bracket(const std::vector<int64_t>& stamps, int64_t t, std::size_t& hint) {
  if (hint >= stamps.size()) hint = 0;
  if (stamps[hint] > t) hint = 0;
  while (hint + 1 < stamps.size() && stamps[hint + 1] <= t) ++hint;
  return hint;
}

double fraction(int64_t a, int64_t b, int64_t t) {
  return b > a ? static_cast<double>(t - a) / static_cast<double>(b - a) : 0.0;
}

}  // namespace

void PoseTrack::add(int64_t stamp_ns, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Eigen::Quaterniond n = q.normalized();
  // Keep consecutive quaternions in one hemisphere so that slerp takes the short way.
  if (!q_.empty() && q_.back().dot(n) < 0.0) n.coeffs() = -n.coeffs();
  stamp_ns_.push_back(stamp_ns);
  p_.push_back(p);
  q_.push_back(n);
}

Eigen::Isometry3d PoseTrack::sample(int64_t t_ns, std::size_t& hint) const {
  const std::size_t i = bracket(stamp_ns_, t_ns, hint);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (i + 1 >= stamp_ns_.size() || t_ns <= stamp_ns_[i]) {
    X.linear() = q_[i].toRotationMatrix();
    X.translation() = p_[i];
    return X;
  }
  const double s = fraction(stamp_ns_[i], stamp_ns_[i + 1], t_ns);
  X.linear() = q_[i].slerp(s, q_[i + 1]).toRotationMatrix();
  X.translation() = (1.0 - s) * p_[i] + s * p_[i + 1];
  return X;
}

PoseTrack::Step PoseTrack::max_gap(int64_t from_ns, int64_t to_ns) const {
  Step best;
  int64_t prev = from_ns;
  for (int64_t t : stamp_ns_) {
    if (t < from_ns) continue;
    if (t > to_ns) {
      t = to_ns;
    }
    const double gap = static_cast<double>(t - prev) * 1e-9;
    if (gap > best.value) best = {gap, t};
    prev = t;
    if (t == to_ns) break;
  }
  const double tail = static_cast<double>(to_ns - prev) * 1e-9;
  if (tail > best.value) best = {tail, to_ns};
  return best;
}

PoseTrack::Step PoseTrack::max_translation_step(int64_t from_ns, int64_t to_ns) const {
  Step best;
  for (std::size_t i = 1; i < stamp_ns_.size(); ++i) {
    if (stamp_ns_[i] < from_ns || stamp_ns_[i - 1] > to_ns) continue;
    const double d = (p_[i] - p_[i - 1]).norm();
    if (d > best.value) best = {d, stamp_ns_[i]};
  }
  return best;
}

PoseTrack::Step PoseTrack::max_rotation_step(int64_t from_ns, int64_t to_ns) const {
  Step best;
  for (std::size_t i = 1; i < stamp_ns_.size(); ++i) {
    if (stamp_ns_[i] < from_ns || stamp_ns_[i - 1] > to_ns) continue;
    const double d = q_[i - 1].angularDistance(q_[i]);
    if (d > best.value) best = {d, stamp_ns_[i]};
  }
  return best;
}

double interpolate(const std::vector<int64_t>& stamp_ns, const std::vector<double>& values, int64_t t_ns,
                   std::size_t& hint) {
  const std::size_t i = bracket(stamp_ns, t_ns, hint);
  if (i + 1 >= stamp_ns.size() || t_ns <= stamp_ns[i]) return values[i];
  const double s = fraction(stamp_ns[i], stamp_ns[i + 1], t_ns);
  return (1.0 - s) * values[i] + s * values[i + 1];
}

}  // namespace egomi::convert
