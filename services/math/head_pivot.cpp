// Head poses about a neck pivot: see head_pivot.hpp.
#include "services/math/head_pivot.hpp"

#include <algorithm>
#include <cmath>

namespace egomi::math {

namespace {

// Below this, cos(pitch) is taken as 0: yaw and roll are then not separable.
constexpr double kGimbalLockTolerance = 1e-9;

}  // namespace

Eigen::Vector3d eye_from_pivot_H() { return {kEyeAheadOfPivot_m, 0.0, kEyeAbovePivot_m}; }

Eigen::Matrix3d head_rotation(const HeadAngles& angles) {
  return (Eigen::AngleAxisd(angles.yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(angles.pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(angles.roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

HeadAngles head_angles(const Eigen::Matrix3d& R_WH) {
  HeadAngles a;
  const double cos_pitch = std::hypot(R_WH(0, 0), R_WH(1, 0));
  a.pitch_rad = std::atan2(-R_WH(2, 0), cos_pitch);
  a.yaw_rad = cos_pitch > kGimbalLockTolerance ? std::atan2(R_WH(1, 0), R_WH(0, 0))
                                               : std::atan2(-R_WH(0, 1), R_WH(1, 1));
  // The roll that completes this yaw and pitch, so the angles rebuild R_WH even near the lock.
  const Eigen::Matrix3d R_x = head_rotation({a.yaw_rad, a.pitch_rad, 0.0}).transpose() * R_WH;
  a.roll_rad = std::atan2(R_x(2, 1), R_x(1, 1));
  return a;
}

Eigen::Isometry3d head_pose_about_pivot(const Eigen::Vector3d& p_WP, const HeadAngles& angles) {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = head_rotation(angles);
  X_WH.translation() = p_WP + X_WH.linear() * eye_from_pivot_H();
  return X_WH;
}

Eigen::Isometry3d head_pose_about_pivot(const Eigen::Vector3d& p_WP, double yaw_rad, double pitch_rad,
                                        double roll_rad) {
  return head_pose_about_pivot(p_WP, HeadAngles{yaw_rad, pitch_rad, roll_rad});
}

HeadAngles head_angles_looking_at(const Eigen::Vector3d& p_WP, const Eigen::Vector3d& p_WT, double roll_rad) {
  // In head axes the target must sit on the optical axis through the eye: T_H = p_PH + l x_H.
  // Undoing the roll first, the eye offset c = Rx(roll) p_PH is fixed, so the yaw must bring
  // T's lateral component to c.y and then the pitch its vertical one to c.z.
  const Eigen::Vector3d c = Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()) * eye_from_pivot_H();
  const Eigen::Vector3d d = p_WT - p_WP;
  const double horizontal_m = std::hypot(d.x(), d.y());
  HeadAngles a{0.0, 0.0, roll_rad};
  a.yaw_rad = std::atan2(d.y(), d.x()) - std::asin(std::clamp(c.y() / horizontal_m, -1.0, 1.0));
  const double forward_m = std::sqrt(std::max(0.0, horizontal_m * horizontal_m - c.y() * c.y()));
  const double in_plane_m = std::hypot(forward_m, d.z());
  a.pitch_rad = std::asin(std::clamp(c.z() / in_plane_m, -1.0, 1.0)) - std::atan2(d.z(), forward_m);
  return a;
}

Eigen::Vector3d neck_pivot_W(const Eigen::Isometry3d& X_WH) {
  return X_WH.translation() - X_WH.linear() * eye_from_pivot_H();
}

Eigen::Isometry3d blend_head_about_pivot(const Eigen::Isometry3d& X_WH_a, const Eigen::Isometry3d& X_WH_b,
                                         double s) {
  const Eigen::Vector3d p_WP_a = neck_pivot_W(X_WH_a);
  const Eigen::Vector3d p_WP = p_WP_a + s * (neck_pivot_W(X_WH_b) - p_WP_a);
  const Eigen::Quaterniond q_a(X_WH_a.linear());
  const Eigen::Quaterniond q_b(X_WH_b.linear());
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = q_a.slerp(s, q_b).normalized().toRotationMatrix();
  X_WH.translation() = p_WP + X_WH.linear() * eye_from_pivot_H();
  return X_WH;
}

}  // namespace egomi::math
