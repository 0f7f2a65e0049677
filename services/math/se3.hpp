// SE(3) and SO(3) helpers shared by the whole stack: poses from and to the IDL's
// position + quaternion (x, y, z, w), the exponential and logarithm maps, projection of a
// 3x3 matrix onto SO(3), and small conveniences. Pure functions, thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace egomi::math {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// A pose as it travels in IDL: position p (m) and unit quaternion q_xyzw = (x, y, z, w).
struct PositionQuaternion {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector4d q_xyzw = Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);
};

/// Quaternions with a norm below this are rejected by pose_from_pq (they carry no rotation).
inline constexpr double kMinQuaternionNorm = 1e-9;

/// Pose X_AB from p_AB (m) and q_AB as (x, y, z, w). The quaternion is normalized first, so
/// any nonzero scale is accepted. Throws MathError on a non-finite value or a quaternion
/// whose norm is below kMinQuaternionNorm.
Eigen::Isometry3d pose_from_pq(const Eigen::Vector3d& p, const Eigen::Vector4d& q_xyzw);
Eigen::Isometry3d pose_from_pq(const PositionQuaternion& pq);

/// Position and canonical unit quaternion of X: w >= 0, and when w == 0 exactly the first
/// nonzero of (x, y, z) is positive, so each rotation has one representation.
PositionQuaternion pq_from_pose(const Eigen::Isometry3d& X);

/// Canonical unit quaternion (x, y, z, w) of a rotation matrix, as in pq_from_pose.
Eigen::Vector4d quaternion_xyzw_from_rotation(const Eigen::Matrix3d& R);

/// Skew-symmetric matrix [w]x with [w]x v = w x v.
Eigen::Matrix3d skew(const Eigen::Vector3d& w);

/// Rotation matrix exp([w]x) of the rotation vector w (axis * angle, rad). Exact at w = 0.
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w);

/// Rotation vector of R with angle in [0, pi]. At exactly pi either sign is valid; the one
/// returned is the one the quaternion extraction yields. Robust near 0 and near pi (it goes
/// through the quaternion, whose extraction picks the best-conditioned component).
Eigen::Vector3d log_so3(const Eigen::Matrix3d& R);

/// Twist xi = [w; v] of X: ROTATION FIRST (as Drake's spatial vectors), w = log_so3(R) and
/// v = V(w)^-1 p with V the SO(3) left Jacobian, so exp_se3(log_se3(X)) == X. Note v is not
/// the translation p unless w = 0.
Vector6d log_se3(const Eigen::Isometry3d& X);

/// Pose exp([xi]^) of the twist xi = [w; v] (rotation first, as log_se3).
Eigen::Isometry3d exp_se3(const Vector6d& xi);

/// Nearest rotation to M in the Frobenius norm, with the singular values of M (descending).
struct So3Projection {
  Eigen::Matrix3d R;
  Eigen::Vector3d singular_values;
  /// det(U V^T) of the SVD M = U S V^T: +1 or -1 (the sign correction that was applied).
  double det_sign;
};

/// R = U diag(1, 1, det(U V^T)) V^T for M = U S V^T. Throws MathError on non-finite M.
So3Projection project_to_so3_with_svd(const Eigen::Matrix3d& M);

/// The rotation part of project_to_so3_with_svd.
Eigen::Matrix3d project_to_so3(const Eigen::Matrix3d& M);

/// Rotation angle of R in [0, pi] (rad), accurate near 0 and pi.
double rotation_angle_rad(const Eigen::Matrix3d& R);

/// True when every entry of X's matrix is finite.
bool is_finite(const Eigen::Isometry3d& X);

/// Rotation about +z by yaw_rad (counter-clockwise seen from above).
Eigen::Matrix3d yaw_rotation(double yaw_rad);

}  // namespace egomi::math
