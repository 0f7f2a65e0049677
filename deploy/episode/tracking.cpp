// Tracking errors: see tracking.hpp.
#include "deploy/episode/tracking.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "services/math/relative.hpp"
#include "services/math/se3.hpp"

namespace egomi::episode {

const char* effector_name(Effector e) {
  switch (e) {
    case Effector::kLeft: return "left hand";
    case Effector::kRight: return "right hand";
    case Effector::kHead: return "head";
  }
  return "?";
}

const Eigen::Isometry3d& pose_of(const math::EeSample& s, Effector e) {
  switch (e) {
    case Effector::kLeft: return s.X_WL;
    case Effector::kRight: return s.X_WR;
    case Effector::kHead: return s.X_WH;
  }
  return s.X_WH;
}

namespace {

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double u) {
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = qa.slerp(u, qb).normalized().toRotationMatrix();
  X.translation() = (1.0 - u) * a.translation() + u * b.translation();
  return X;
}

}  // namespace

Eigen::Isometry3d pose_at(const Trajectory& trajectory, Effector e, double t_s) {
  assert(!trajectory.empty());
  const auto& t = trajectory.t_s;
  if (t_s <= t.front()) return pose_of(trajectory.ee.front(), e);
  if (t_s >= t.back()) return pose_of(trajectory.ee.back(), e);
  const auto hi = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t_s) - t.begin());
  const std::size_t lo = hi - 1;
  const double span_s = t[hi] - t[lo];
  const double u = span_s > 0.0 ? (t_s - t[lo]) / span_s : 0.0;
  return interpolate(pose_of(trajectory.ee[lo], e), pose_of(trajectory.ee[hi], e), u);
}

PoseError pose_error(const Eigen::Isometry3d& X_ref, const Eigen::Isometry3d& X_meas) {
  PoseError err;
  err.position_m = (X_meas.translation() - X_ref.translation()).norm();
  err.rotation_rad = math::rotation_angle_rad(X_ref.linear().transpose() * X_meas.linear());
  return err;
}

ErrorSeries errors_against(const Trajectory& reference, const Trajectory& measured) {
  ErrorSeries out;
  if (reference.empty()) return out;
  for (std::size_t i = 0; i < measured.t_s.size(); ++i) {
    const double t_s = measured.t_s[i];
    if (t_s < reference.t_s.front() || t_s > reference.t_s.back()) continue;
    out.t_s.push_back(t_s);
    for (int e = 0; e < kEffectors; ++e) {
      const auto eff = static_cast<Effector>(e);
      out.per_effector[e].push_back(pose_error(pose_at(reference, eff, t_s), pose_of(measured.ee[i], eff)));
    }
  }
  return out;
}

double tracking_lag_s(const Trajectory& reference, const Trajectory& measured, Effector e, double max_lag_s,
                      double step_s) {
  if (reference.empty() || measured.empty() || step_s <= 0.0) return 0.0;
  double best_lag_s = 0.0;
  double best_error = std::numeric_limits<double>::infinity();
  const int steps = static_cast<int>(std::lround(max_lag_s / step_s));
  for (int k = -steps; k <= steps; ++k) {
    const double lag_s = k * step_s;
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < measured.t_s.size(); ++i) {
      const double t_s = measured.t_s[i] - lag_s;
      // The same samples for every shift: those whose reference exists at every shift tried.
      if (measured.t_s[i] - max_lag_s < reference.t_s.front() || measured.t_s[i] + max_lag_s > reference.t_s.back()) continue;
      const PoseError err = pose_error(pose_at(reference, e, t_s), pose_of(measured.ee[i], e));
      sum += e == Effector::kHead ? err.rotation_rad : err.position_m;
      ++n;
    }
    if (n > 0 && sum / static_cast<double>(n) < best_error) {
      best_error = sum / static_cast<double>(n);
      best_lag_s = lag_s;
    }
  }
  return best_lag_s;
}

Trajectory demonstration_on_robot(const std::vector<math::EeSample>& demo_frames, double demo_fps,
                                  const math::EeSample& anchor, double anchor_t_s) {
  Trajectory out;
  if (demo_frames.empty() || demo_fps <= 0.0) return out;
  // As the gateway composes a relative chunk onto the robot's pose now (services/math/relative).
  out.ee = math::chunk_to_absolute(math::chunk_to_relative(demo_frames, demo_frames.front()), anchor);
  for (std::size_t i = 0; i < out.ee.size(); ++i) out.t_s.push_back(anchor_t_s + static_cast<double>(i) / demo_fps);
  return out;
}

}  // namespace egomi::episode
