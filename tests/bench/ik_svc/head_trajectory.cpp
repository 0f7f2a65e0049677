// Human head trajectories about a neck pivot: random key poses, minimum-jerk segments, timed
// to a peak angular speed (see head_trajectory.hpp).
#include "tests/bench/ik_svc/head_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "services/math/se3.hpp"

namespace egomi::ik {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Key poses, segments and rests (head_trajectory.hpp).
constexpr double kStepMin_rad = 20.0 * kDeg;
constexpr double kStepMax_rad = 90.0 * kDeg;
constexpr double kSpeedFractionMin = 0.6;
constexpr double kDwellMax_s = 0.4;
// A minimum-jerk segment's peak rate is 15/8 of its mean rate.
constexpr double kMinJerkPeakOverMean = 1.875;

HeadPose blend(const HeadPose& a, const HeadPose& b, double s) {
  HeadPose h;
  h.angles.yaw_rad = a.angles.yaw_rad + s * (b.angles.yaw_rad - a.angles.yaw_rad);
  h.angles.pitch_rad = a.angles.pitch_rad + s * (b.angles.pitch_rad - a.angles.pitch_rad);
  h.angles.roll_rad = a.angles.roll_rad + s * (b.angles.roll_rad - a.angles.roll_rad);
  h.dp_C0P = a.dp_C0P + s * (b.dp_C0P - a.dp_C0P);
  return h;
}

double min_jerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

// Peak angular speed (rad/s) of the minimum-jerk motion from a to b in 1 s; in T seconds
// the same motion peaks at this / T.
double unit_peak_speed_rad_s(const HeadPose& a, const HeadPose& b) {
  constexpr int kSteps = 400;
  double peak = 0.0;
  Eigen::Matrix3d R_prev = math::head_rotation(a.angles);
  for (int i = 1; i <= kSteps; ++i) {
    const Eigen::Matrix3d R = math::head_rotation(blend(a, b, min_jerk(i / static_cast<double>(kSteps))).angles);
    peak = std::max(peak, angle_between_rad(R_prev, R) * kSteps);
    R_prev = R;
  }
  return peak;
}

// A random key pose inside the envelope, 20-90 deg of rotation away from `from`.
HeadPose random_key(const HeadPose& from, std::mt19937& rng) {
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const Eigen::Matrix3d R_from = math::head_rotation(from.angles);
  for (;;) {
    HeadPose h;
    h.angles = {u(-kHeadYawMax_rad, kHeadYawMax_rad), u(-kHeadPitchUpMax_rad, kHeadPitchDownMax_rad),
                u(-kHeadRollMax_rad, kHeadRollMax_rad)};
    h.dp_C0P = {u(-kPivotShiftMax_m, kPivotShiftMax_m), u(-kPivotShiftMax_m, kPivotShiftMax_m),
                u(-kPivotShiftMax_m, kPivotShiftMax_m)};
    const double step = angle_between_rad(R_from, math::head_rotation(h.angles));
    if (step >= kStepMin_rad && step <= kStepMax_rad) return h;
  }
}

// One head trajectory: minimum-jerk segments between random key poses from the nominal
// pose, timed so that its peak angular speed is peak_speed_rad_s, sampled at 50 Hz for 6 s.
class HeadTrajectory {
 public:
  HeadTrajectory(double peak_speed_rad_s, std::mt19937& rng) : peak_rad_s_(peak_speed_rad_s) {
    const double horizon_s = kHeadTrajectoryTicks / kHeadTrajectoryRate_hz;
    while (end_s() < horizon_s) append(rng);
    // One segment that ends inside the horizon at full speed: the trajectory peaks at exactly
    // the case's speed (the others are slower). Speeding it up only shortens it.
    std::vector<std::size_t> inside;
    for (std::size_t i = 0; i < segments_.size(); ++i) {
      if (segments_[i].start_s + segments_[i].duration_s <= horizon_s) inside.push_back(i);
    }
    const std::size_t full = inside.empty()
                                 ? 0
                                 : inside[std::uniform_int_distribution<std::size_t>(0, inside.size() - 1)(rng)];
    segments_[full].speed_fraction = 1.0;
    retime();
    while (end_s() < horizon_s) append(rng);
  }

  HeadPose at(double t_s) const {
    for (const Segment& s : segments_) {
      if (t_s <= s.start_s + s.duration_s) return blend(s.from, s.to, min_jerk((t_s - s.start_s) / s.duration_s));
      if (t_s < s.start_s + s.duration_s + s.dwell_s) return s.to;
    }
    return segments_.back().to;
  }

 private:
  struct Segment {
    HeadPose from, to;
    double unit_peak_rad_s = 0.0;  // unit_peak_speed_rad_s(from, to)
    double speed_fraction = 1.0;   // its peak speed over the case's
    double dwell_s = 0.0;          // rest at `to` afterwards
    double start_s = 0.0, duration_s = 0.0;
  };

  void append(std::mt19937& rng) {
    Segment s;
    s.from = segments_.empty() ? HeadPose{} : segments_.back().to;
    s.to = random_key(s.from, rng);
    s.unit_peak_rad_s = unit_peak_speed_rad_s(s.from, s.to);
    const double shortest_s = s.unit_peak_rad_s / peak_rad_s_;  // at full speed
    const double max_shift_m = kPivotSpeedMax_m_s * shortest_s / kMinJerkPeakOverMean;
    const Eigen::Vector3d shift = s.to.dp_C0P - s.from.dp_C0P;
    if (shift.norm() > max_shift_m) s.to.dp_C0P = s.from.dp_C0P + shift * (max_shift_m / shift.norm());
    s.speed_fraction = std::uniform_real_distribution<double>(kSpeedFractionMin, 1.0)(rng);
    s.dwell_s = std::uniform_real_distribution<double>(0.0, kDwellMax_s)(rng);
    segments_.push_back(s);
    retime();
  }

  void retime() {
    double t_s = 0.0;
    for (Segment& s : segments_) {
      s.start_s = t_s;
      s.duration_s = s.unit_peak_rad_s / (s.speed_fraction * peak_rad_s_);
      t_s += s.duration_s + s.dwell_s;
    }
  }

  double end_s() const {
    return segments_.empty() ? 0.0 : segments_.back().start_s + segments_.back().duration_s + segments_.back().dwell_s;
  }

  double peak_rad_s_;
  std::vector<Segment> segments_;
};

}  // namespace

Eigen::Isometry3d X_C0C(const HeadPose& h) {
  const Eigen::Vector3d p_C0P = -math::eye_from_pivot_H() + h.dp_C0P;
  return math::head_pose_about_pivot(p_C0P, h.angles);
}

double angle_between_rad(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return math::rotation_angle_rad(R_a.transpose() * R_b);
}

std::vector<std::vector<HeadPose>> make_head_trajectories(int count, double peak_speed_rad_s, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::vector<HeadPose>> out;
  for (int t = 0; t < count; ++t) {
    const HeadTrajectory trajectory(peak_speed_rad_s, rng);
    std::vector<HeadPose> ticks;
    for (int k = 0; k <= kHeadTrajectoryTicks; ++k) ticks.push_back(trajectory.at(k / kHeadTrajectoryRate_hz));
    out.push_back(std::move(ticks));
  }
  return out;
}

double peak_angular_speed_rad_s(const std::vector<std::vector<HeadPose>>& trajectories) {
  double peak = 0.0;
  for (const auto& ticks : trajectories) {
    for (std::size_t k = 1; k < ticks.size(); ++k) {
      peak = std::max(peak, angle_between_rad(math::head_rotation(ticks[k - 1].angles),
                                              math::head_rotation(ticks[k].angles)) * kHeadTrajectoryRate_hz);
    }
  }
  return peak;
}

double peak_pivot_speed_m_s(const std::vector<std::vector<HeadPose>>& trajectories) {
  double peak = 0.0;
  for (const auto& ticks : trajectories) {
    for (std::size_t k = 1; k < ticks.size(); ++k) {
      peak = std::max(peak, (ticks[k].dp_C0P - ticks[k - 1].dp_C0P).norm() * kHeadTrajectoryRate_hz);
    }
  }
  return peak;
}

}  // namespace egomi::ik
