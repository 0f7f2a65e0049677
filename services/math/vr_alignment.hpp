// VR-to-robot-base alignment (paper, data collection): convert OpenXR poses to the z-up
// robot convention, find the base frame from the first timestep of an episode, and carry
// the controllers and headset through the rig calibration to TCP and head-camera poses in
// the base frame. Pure functions, thread-safe.
//
// Calibration chain, paper notation -> code (Drake monogram: X_AB is the pose of B in A):
//
//   T_TCP^B(t) = T_V^B  T_V(t)  T_flange  T_flange->TCP
//   X_BT(t)    = X_BV * X_VG(t) * X_GF    * X_FT           (apply_calibration)
//   X_BC(t)    = X_BV * X_VH(t) * X_HC    (T_head->cam)     (head_camera_in_base)
//
// V: the VR world after openxr_to_robot (z up, x forward). B: robot base. G: controller
// grip. F: gripper flange. T: tool centre point. H: headset. C: head camera.
// Each factor is expressed in the frame its left neighbour ends in (X_BV X_VG: G in B);
// a point given in the TCP frame is mapped by X_FT first.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace egomi::math {

/// M = [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]: maps OpenXR axes (x right, y up, -z forward)
/// to robot axes (x forward, y left, z up). M (0, 0, -1) = +x, M (0, 1, 0) = +z.
Eigen::Matrix3d openxr_to_robot_rotation();

/// M X_openxr M^-1: re-expresses both the OpenXR reference frame and the tracked body's
/// frame in robot convention (a body's robot x axis is its OpenXR forward, -z). Positions
/// in metres; applied once, at the capture boundary.
Eigen::Isometry3d openxr_to_robot(const Eigen::Isometry3d& X_openxr);

/// An end-effector z axis whose xy projection is shorter than this (sin 1 deg: the axis is
/// within 1 deg of vertical, up or down) has no usable yaw and is left out of the mean.
inline constexpr double kVerticalAxisTolerance = 0.01745240643728351;  // sin(1 deg)

/// The circular mean is rejected when the resultant of the unit projected axes is shorter
/// than this (2 sin 1 deg: the two yaws are within 2 deg of opposite and cancel).
inline constexpr double kYawCancelTolerance = 0.03490481287456702;  // 2 sin(1 deg)

/// Result of the alignment, with what went into it (for episode metadata).
struct VrAlignment {
  Eigen::Isometry3d X_BV = Eigen::Isometry3d::Identity();  // the paper's T_V^B
  double yaw_rad = 0.0;      // yaw of B in V, in (-pi, pi]
  bool used_left = false;    // false: left z axis within 1 deg of vertical, excluded
  bool used_right = false;
};

/// Base frame from the first timestep. Inputs are in V (z up): X_VL, X_VR the left and
/// right end-effector (TCP) poses, X_VG X_GF X_FT, and X_VH the headset.
///  1. For each end-effector project its z axis (third column of R) on the xy plane;
///     projections shorter than kVerticalAxisTolerance are excluded (defined behaviour:
///     the other one alone sets the yaw).
///  2. yaw = atan2 of the sum of the unit projections (circular mean, wraps at +-pi).
///  3. B in V: X_VB = [Rz(yaw), (head.x, head.y, 0)]; returns X_BV = X_VB^-1.
/// Throws MathError: non-finite input; "vr alignment: both end-effector z axes are
/// vertical ..."; "vr alignment: end-effector yaws cancel (opposite directions) ...".
VrAlignment compute_vr_alignment_details(const Eigen::Isometry3d& X_VL,
                                         const Eigen::Isometry3d& X_VR,
                                         const Eigen::Isometry3d& X_VH);

/// The X_BV of compute_vr_alignment_details.
Eigen::Isometry3d compute_vr_alignment(const Eigen::Isometry3d& X_VL,
                                       const Eigen::Isometry3d& X_VR,
                                       const Eigen::Isometry3d& X_VH);

/// Fixed transforms of the capture rig, from calibration (identity until calibrated).
struct RigCalibration {
  Eigen::Isometry3d X_GF_left = Eigen::Isometry3d::Identity();   // grip -> flange
  Eigen::Isometry3d X_GF_right = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_FT_left = Eigen::Isometry3d::Identity();   // flange -> TCP
  Eigen::Isometry3d X_FT_right = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_HC = Eigen::Isometry3d::Identity();        // headset -> head camera
};

enum class Hand { kLeft, kRight };

/// X_BT = X_BV * X_VG * X_GF * X_FT (see the chain above). With X_BV = identity this is
/// the TCP pose in V that compute_vr_alignment expects.
Eigen::Isometry3d apply_calibration(const Eigen::Isometry3d& X_BV,
                                    const Eigen::Isometry3d& X_VG,
                                    const Eigen::Isometry3d& X_GF,
                                    const Eigen::Isometry3d& X_FT);

/// apply_calibration with the given hand's X_GF and X_FT.
Eigen::Isometry3d tcp_in_base(const Eigen::Isometry3d& X_BV, const Eigen::Isometry3d& X_VG,
                              const RigCalibration& calibration, Hand hand);

/// X_BC = X_BV * X_VH * X_HC: the head camera in the base frame.
Eigen::Isometry3d head_camera_in_base(const Eigen::Isometry3d& X_BV,
                                      const Eigen::Isometry3d& X_VH,
                                      const Eigen::Isometry3d& X_HC);

}  // namespace egomi::math
