// Human head trajectories for the head-envelope rows of benchmark `ik`: a head turned about a
// neck pivot (services/math/head_pivot.hpp: the eyes 0.09 m in front of and 0.07 m above it)
// through random key poses of the envelope, minimum-jerk segments between them, each
// trajectory timed so that its peak angular speed is the case's. Poses are relative to the
// nominal camera frame C0 (x forward along the optical axis, y left, z up): a design's target
// is X_WC0 * X_C0C(pose). Deterministic for a seed; pure functions, thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "services/math/head_pivot.hpp"

namespace egomi::ik {

// The envelope, in head_pivot.hpp's angles (positive yaw looks left, positive pitch DOWN).
inline constexpr double kHeadYawMax_rad = 90.0 * M_PI / 180.0;
inline constexpr double kHeadPitchDownMax_rad = 45.0 * M_PI / 180.0;
inline constexpr double kHeadPitchUpMax_rad = 20.0 * M_PI / 180.0;
inline constexpr double kHeadRollMax_rad = 10.0 * M_PI / 180.0;
inline constexpr double kPivotShiftMax_m = 0.10;  // per axis, from the nominal pivot
// The pivot translates at most this fast (m/s): a segment's pivot shift is shortened when its
// rotation is quick, so that a small fast turn does not carry the head 0.3 m in 0.3 s.
inline constexpr double kPivotSpeedMax_m_s = 0.5;
// Sampling: 6 s at ik_svc's 50 Hz, ticks 0..kHeadTrajectoryTicks.
inline constexpr double kHeadTrajectoryRate_hz = 50.0;
inline constexpr int kHeadTrajectoryTicks = 300;

/// A human head pose relative to the nominal one: the angles, and the neck pivot's shift from
/// its nominal place expressed in C0 (m). HeadPose{} is the nominal pose.
struct HeadPose {
  math::HeadAngles angles;
  Eigen::Vector3d dp_C0P = Eigen::Vector3d::Zero();
};

/// The camera of a head in pose h in C0 (identity for HeadPose{}): the head turned about its
/// pivot, which sits behind and below the nominal eye and is shifted by h.dp_C0P.
Eigen::Isometry3d X_C0C(const HeadPose& h);

/// `count` trajectories, each the poses at ticks 0..kHeadTrajectoryTicks (tick 0 is the
/// nominal pose, where every trajectory starts at rest). Between consecutive key poses the
/// head turns 20-90 deg (a gaze shift, neither a flicker nor a half turn), each segment peaks
/// at 60-100 % of peak_speed_rad_s and one segment inside the 6 s at exactly 100 %, the head
/// rests 0-0.4 s at each key pose.
std::vector<std::vector<HeadPose>> make_head_trajectories(int count, double peak_speed_rad_s, uint32_t seed);

/// The largest angular speed (rad/s) and pivot speed (m/s) between consecutive ticks: what the
/// solver sees.
double peak_angular_speed_rad_s(const std::vector<std::vector<HeadPose>>& trajectories);
double peak_pivot_speed_m_s(const std::vector<std::vector<HeadPose>>& trajectories);

/// The angle between two rotations (rad).
double angle_between_rad(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace egomi::ik
