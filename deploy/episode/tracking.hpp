// Tracking errors of the three end-effectors (left hand, right hand, head): measured poses
// against commanded targets, and against the demonstration the replay server serves mapped
// onto the robot. Pure functions over sampled trajectories; times in seconds.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "services/math/ee_vector.hpp"

namespace egomi::episode {

enum class Effector { kLeft = 0, kRight = 1, kHead = 2 };
inline constexpr int kEffectors = 3;
const char* effector_name(Effector e);
const Eigen::Isometry3d& pose_of(const math::EeSample& s, Effector e);

// A trajectory: samples at increasing times t_s.
struct Trajectory {
  std::vector<double> t_s;
  std::vector<math::EeSample> ee;
  bool empty() const { return t_s.empty(); }
};

// The pose at t_s, positions linear and rotations slerp between the neighbouring samples;
// clamped to the first and last sample. Requires a non-empty trajectory.
Eigen::Isometry3d pose_at(const Trajectory& trajectory, Effector e, double t_s);

// Position (m) and rotation (rad) error of one measured pose against its reference.
struct PoseError {
  double position_m = 0.0;
  double rotation_rad = 0.0;
};
PoseError pose_error(const Eigen::Isometry3d& X_ref, const Eigen::Isometry3d& X_meas);

// Error series, one entry per measured sample whose time lies inside the reference's span.
struct ErrorSeries {
  std::vector<double> t_s;
  std::vector<PoseError> per_effector[kEffectors];
};

// Measured against commanded: the reference at the measured sample's time.
ErrorSeries errors_against(const Trajectory& reference, const Trajectory& measured);

// How far the measured effector trails the reference: the shift tau (s, in steps of step_s
// within [-max_lag_s, max_lag_s]) that minimises the mean error of measured(t) against
// reference(t - tau), rotation for the head and position for the hands. 0 without samples.
double tracking_lag_s(const Trajectory& reference, const Trajectory& measured, Effector e,
                      double max_lag_s = 0.2, double step_s = 0.005);

// The demonstration (frames at demo_fps from t = 0) mapped onto the robot: each effector's
// motion is applied from the measured pose X_anchor at anchor_t_s, as the gateway composes a
// relative chunk with the state of its observation: X(t) = X_anchor X_demo(0)^-1 X_demo(t - anchor_t_s).
// Times outside the demonstration are left out.
Trajectory demonstration_on_robot(const std::vector<math::EeSample>& demo_frames, double demo_fps,
                                  const math::EeSample& anchor, double anchor_t_s);

}  // namespace egomi::episode
