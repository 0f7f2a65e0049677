// OpenXR conversion, VR-to-base alignment and the rig calibration chain: see
// vr_alignment.hpp.
#include "services/math/vr_alignment.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "services/math/math_error.hpp"
#include "services/math/se3.hpp"

namespace egomi::math {
namespace {

// Unit xy projection of the pose's z axis, or false if the axis is near vertical.
bool projected_z_axis(const Eigen::Isometry3d& X_VE, Eigen::Vector2d* u) {
  const Eigen::Vector2d xy = X_VE.linear().col(2).head<2>();
  const double n = xy.norm();
  if (n < kVerticalAxisTolerance) return false;
  *u = xy / n;
  return true;
}

}  // namespace

Eigen::Matrix3d openxr_to_robot_rotation() {
  Eigen::Matrix3d M;
  M << 0.0, 0.0, -1.0,
       -1.0, 0.0, 0.0,
       0.0, 1.0, 0.0;
  return M;
}

Eigen::Isometry3d openxr_to_robot(const Eigen::Isometry3d& X_openxr) {
  const Eigen::Matrix3d M = openxr_to_robot_rotation();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = M * X_openxr.linear() * M.transpose();
  X.translation() = M * X_openxr.translation();
  return X;
}

VrAlignment compute_vr_alignment_details(const Eigen::Isometry3d& X_VL,
                                         const Eigen::Isometry3d& X_VR,
                                         const Eigen::Isometry3d& X_VH) {
  if (!is_finite(X_VL) || !is_finite(X_VR) || !is_finite(X_VH)) {
    throw MathError("vr alignment: non-finite end-effector or head pose");
  }
  VrAlignment out;
  Eigen::Vector2d u_left = Eigen::Vector2d::Zero();
  Eigen::Vector2d u_right = Eigen::Vector2d::Zero();
  out.used_left = projected_z_axis(X_VL, &u_left);
  out.used_right = projected_z_axis(X_VR, &u_right);
  if (!out.used_left && !out.used_right) {
    std::ostringstream msg;
    msg << "vr alignment: both end-effector z axes are vertical (xy projection shorter "
           "than "
        << kVerticalAxisTolerance << "), yaw undefined";
    throw MathError(msg.str());
  }
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  if (out.used_left) sum += u_left;
  if (out.used_right) sum += u_right;
  if (sum.norm() < kYawCancelTolerance) {
    std::ostringstream msg;
    msg << "vr alignment: end-effector yaws cancel (opposite directions; resultant "
        << sum.norm() << " below " << kYawCancelTolerance << "), yaw undefined";
    throw MathError(msg.str());
  }
  out.yaw_rad = std::atan2(sum.y(), sum.x());
  if (out.yaw_rad <= -std::numbers::pi) out.yaw_rad = std::numbers::pi;  // atan2(-0, x<0)
  Eigen::Isometry3d X_VB = Eigen::Isometry3d::Identity();
  X_VB.linear() = yaw_rotation(out.yaw_rad);
  X_VB.translation() = Eigen::Vector3d(X_VH.translation().x(), X_VH.translation().y(), 0.0);
  out.X_BV = X_VB.inverse();
  return out;
}

Eigen::Isometry3d compute_vr_alignment(const Eigen::Isometry3d& X_VL,
                                       const Eigen::Isometry3d& X_VR,
                                       const Eigen::Isometry3d& X_VH) {
  return compute_vr_alignment_details(X_VL, X_VR, X_VH).X_BV;
}

Eigen::Isometry3d apply_calibration(const Eigen::Isometry3d& X_BV,
                                    const Eigen::Isometry3d& X_VG,
                                    const Eigen::Isometry3d& X_GF,
                                    const Eigen::Isometry3d& X_FT) {
  return X_BV * X_VG * X_GF * X_FT;
}

Eigen::Isometry3d tcp_in_base(const Eigen::Isometry3d& X_BV, const Eigen::Isometry3d& X_VG,
                              const RigCalibration& calibration, Hand hand) {
  if (hand == Hand::kLeft) {
    return apply_calibration(X_BV, X_VG, calibration.X_GF_left, calibration.X_FT_left);
  }
  return apply_calibration(X_BV, X_VG, calibration.X_GF_right, calibration.X_FT_right);
}

Eigen::Isometry3d head_camera_in_base(const Eigen::Isometry3d& X_BV,
                                      const Eigen::Isometry3d& X_VH,
                                      const Eigen::Isometry3d& X_HC) {
  return X_BV * X_VH * X_HC;
}

}  // namespace egomi::math
