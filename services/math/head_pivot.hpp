// Human head poses about a neck pivot. A person turns the head about the top of the neck
// (roughly the atlanto-occipital joint), behind and below the eyes, so the eyes (the head
// camera H) translate whenever the head yaws or pitches; a camera spun about its own optical
// centre is not what a human demonstration looks like. These helpers build the head camera
// pose from the pivot and three angles (or a point to look at), recover the pivot from a head
// pose, and interpolate two head poses about their pivots. Pure functions, thread-safe.
//
// Frames: W the world (z up, x forward); H the head camera (x along the optical axis, y left,
// z up in the image), the head frame of the 29-D vector; P the neck pivot, whose axes are the
// head's (P turns with the head). Units m, rad.
#pragma once

#include <Eigen/Geometry>

namespace egomi::math {

/// The eye point (H's origin) relative to the pivot, along the head's own axes: this far in
/// front of the pivot (x_H) ...
inline constexpr double kEyeAheadOfPivot_m = 0.09;
/// ... and this far above it (z_H). |p_PH| = 0.114 m.
inline constexpr double kEyeAbovePivot_m = 0.07;

/// p_PH expressed in H (and P): (kEyeAheadOfPivot_m, 0, kEyeAbovePivot_m).
Eigen::Vector3d eye_from_pivot_H();

/// Head orientation as a person would describe it. Applied in this order from the upright,
/// forward-looking head (R_WH = identity): yaw about world z (positive = look left), then
/// pitch about the head's y (positive = look DOWN, since +pitch about y tilts x below the
/// horizon), then roll about the optical axis x_H (positive = left ear up).
struct HeadAngles {
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

/// R_WH = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d head_rotation(const HeadAngles& angles);

/// The angles of R_WH, the inverse of head_rotation for |pitch| < pi/2 (yaw and roll in
/// (-pi, pi], pitch in [-pi/2, pi/2]). Near |pitch| = pi/2 yaw and roll are not separable:
/// the split is arbitrary, but head_rotation(head_angles(R)) is R.
HeadAngles head_angles(const Eigen::Matrix3d& R_WH);

/// X_WH of a head turned by `angles` about the neck pivot at p_WP:
///   R_WH = head_rotation(angles),  p_WH = p_WP + R_WH * eye_from_pivot_H().
Eigen::Isometry3d head_pose_about_pivot(const Eigen::Vector3d& p_WP, const HeadAngles& angles);
Eigen::Isometry3d head_pose_about_pivot(const Eigen::Vector3d& p_WP, double yaw_rad, double pitch_rad,
                                        double roll_rad = 0.0);

/// The yaw and pitch that put the point p_WT on the optical axis, in front of the eye, of a
/// head turned about the pivot p_WP with the given roll (closed form; the eye moves with the
/// angles). Meaningful for a target farther from the pivot than the eye, off the vertical
/// through the pivot.
HeadAngles head_angles_looking_at(const Eigen::Vector3d& p_WP, const Eigen::Vector3d& p_WT, double roll_rad = 0.0);

/// The neck pivot of a head pose: p_WP = p_WH - R_WH * eye_from_pivot_H().
Eigen::Vector3d neck_pivot_W(const Eigen::Isometry3d& X_WH);

/// The head between X_WH_a (s = 0) and X_WH_b (s = 1) the way a head moves: the pivot on the
/// straight line between the two pivots, the rotation by slerp (the shorter way), the eye
/// carried by that rotation about the pivot (so a 90 degree turn keeps the eye on its sphere
/// about the pivot instead of cutting the chord). s is not clamped.
Eigen::Isometry3d blend_head_about_pivot(const Eigen::Isometry3d& X_WH_a, const Eigen::Isometry3d& X_WH_b,
                                         double s);

}  // namespace egomi::math
