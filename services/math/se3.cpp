// SE(3) / SO(3) helpers: see se3.hpp. The rotation maps go through the unit quaternion,
// whose extraction from a matrix (Shepperd's method, as in Eigen) stays accurate at angles
// near 0 and near pi; the SE(3) Jacobian coefficients switch to Taylor series near 0.
#include "services/math/se3.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/SVD>

#include "services/math/math_error.hpp"

namespace egomi::math {
namespace {

// Below this angle (rad) the Jacobian coefficients use their Taylor series to theta^4;
// the truncation error is below 1e-19 there, and the closed forms lose digits below it.
constexpr double kSeriesAngle = 1e-3;

Eigen::Quaterniond canonical(Eigen::Quaterniond q) {
  q.normalize();
  bool flip = q.w() < 0.0;
  if (q.w() == 0.0) {
    for (int i = 0; i < 3; ++i) {
      if (q.vec()(i) != 0.0) {
        flip = q.vec()(i) < 0.0;
        break;
      }
    }
  }
  if (flip) q.coeffs() = -q.coeffs();
  return q;
}

// (1 - cos t) / t^2 and (t - sin t) / t^3: the coefficients of V = I + B W + C W^2.
void left_jacobian_coefficients(double theta, double* B, double* C) {
  const double t2 = theta * theta;
  if (theta < kSeriesAngle) {
    *B = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    *C = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    return;
  }
  const double s_half = std::sin(0.5 * theta);
  *B = 2.0 * s_half * s_half / t2;
  *C = (theta - std::sin(theta)) / (t2 * theta);
}

// (1 - (t/2) cot(t/2)) / t^2: the coefficient of V^-1 = I - W / 2 + D W^2.
double inverse_left_jacobian_coefficient(double theta) {
  const double t2 = theta * theta;
  if (theta < kSeriesAngle) return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  const double h = 0.5 * theta;
  return (1.0 - h * std::cos(h) / std::sin(h)) / t2;
}

}  // namespace

Eigen::Isometry3d pose_from_pq(const Eigen::Vector3d& p, const Eigen::Vector4d& q_xyzw) {
  if (!p.allFinite() || !q_xyzw.allFinite()) {
    throw MathError("pose_from_pq: non-finite position or quaternion");
  }
  const double norm = q_xyzw.norm();
  if (norm < kMinQuaternionNorm) {
    std::ostringstream msg;
    msg << "pose_from_pq: quaternion norm " << norm << " is below " << kMinQuaternionNorm;
    throw MathError(msg.str());
  }
  const Eigen::Quaterniond q(q_xyzw(3) / norm, q_xyzw(0) / norm, q_xyzw(1) / norm,
                             q_xyzw(2) / norm);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = p;
  return X;
}

Eigen::Isometry3d pose_from_pq(const PositionQuaternion& pq) {
  return pose_from_pq(pq.p, pq.q_xyzw);
}

Eigen::Vector4d quaternion_xyzw_from_rotation(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q = canonical(Eigen::Quaterniond(R));
  return q.coeffs();  // Eigen stores coefficients as (x, y, z, w).
}

PositionQuaternion pq_from_pose(const Eigen::Isometry3d& X) {
  return PositionQuaternion{X.translation(), quaternion_xyzw_from_rotation(X.linear())};
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0.0, -w.z(), w.y(),
       w.z(), 0.0, -w.x(),
       -w.y(), w.x(), 0.0;
  return W;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  // sin(theta / 2) / theta, with its series where the quotient would lose digits.
  const double k = theta < kSeriesAngle
                       ? 0.5 - theta * theta / 48.0 + theta * theta * theta * theta / 3840.0
                       : std::sin(0.5 * theta) / theta;
  const Eigen::Quaterniond q(std::cos(0.5 * theta), k * w.x(), k * w.y(), k * w.z());
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q = canonical(Eigen::Quaterniond(R));
  const double n = q.vec().norm();
  if (n == 0.0) return Eigen::Vector3d::Zero();
  const double theta = 2.0 * std::atan2(n, q.w());
  return q.vec() * (theta / n);
}

Vector6d log_se3(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d w = log_so3(X.linear());
  const Eigen::Matrix3d W = skew(w);
  const double D = inverse_left_jacobian_coefficient(w.norm());
  const Eigen::Matrix3d V_inv = Eigen::Matrix3d::Identity() - 0.5 * W + D * W * W;
  Vector6d xi;
  xi.head<3>() = w;
  xi.tail<3>() = V_inv * X.translation();
  return xi;
}

Eigen::Isometry3d exp_se3(const Vector6d& xi) {
  const Eigen::Vector3d w = xi.head<3>();
  const Eigen::Matrix3d W = skew(w);
  double B = 0.0;
  double C = 0.0;
  left_jacobian_coefficients(w.norm(), &B, &C);
  const Eigen::Matrix3d V = Eigen::Matrix3d::Identity() + B * W + C * W * W;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = exp_so3(w);
  X.translation() = V * xi.tail<3>();
  return X;
}

So3Projection project_to_so3_with_svd(const Eigen::Matrix3d& M) {
  if (!M.allFinite()) throw MathError("project_to_so3: non-finite matrix");
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  const double d = (U * V.transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector3d diag(1.0, 1.0, d);
  return So3Projection{U * diag.asDiagonal() * V.transpose(), svd.singularValues(), d};
}

Eigen::Matrix3d project_to_so3(const Eigen::Matrix3d& M) {
  return project_to_so3_with_svd(M).R;
}

double rotation_angle_rad(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(R).normalized();
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

bool is_finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

Eigen::Matrix3d yaw_rotation(double yaw_rad) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  Eigen::Matrix3d R;
  R << c, -s, 0.0,
       s, c, 0.0,
       0.0, 0.0, 1.0;
  return R;
}

}  // namespace egomi::math
