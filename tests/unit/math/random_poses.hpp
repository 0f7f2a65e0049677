// Seeded generators for the math property tests: uniform random rotations (normalized
// 4-D Gaussians are uniform on S^3, hence uniform on SO(3)), positions and EeSamples.
// Every test that uses one prints its seed with SCOPED_TRACE.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "services/math/ee_vector.hpp"

namespace egomi::math::test_support {

inline std::string seed_trace(std::uint64_t seed) { return "seed = " + std::to_string(seed); }

class RandomPoses {
 public:
  explicit RandomPoses(std::uint64_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }

  /// Uniform on the unit sphere S^3, (x, y, z, w), canonical w >= 0.
  Eigen::Vector4d unit_quaternion_xyzw() {
    std::normal_distribution<> normal;
    Eigen::Vector4d q;
    do {
      q = Eigen::Vector4d(normal(rng_), normal(rng_), normal(rng_), normal(rng_));
    } while (q.norm() < 1e-6);
    q.normalize();
    return q(3) < 0.0 ? Eigen::Vector4d(-q) : q;
  }

  Eigen::Vector3d unit_vector() {
    const Eigen::Vector4d q = unit_quaternion_xyzw();
    Eigen::Vector3d v = q.head<3>();
    return v.norm() > 1e-6 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitX();
  }

  Eigen::Matrix3d rotation() {
    const Eigen::Vector4d q = unit_quaternion_xyzw();
    return Eigen::Quaterniond(q(3), q(0), q(1), q(2)).toRotationMatrix();
  }

  /// Uniform in the cube [-half_extent_m, half_extent_m]^3.
  Eigen::Vector3d position(double half_extent_m = 2.0) {
    return Eigen::Vector3d(uniform(-half_extent_m, half_extent_m),
                           uniform(-half_extent_m, half_extent_m),
                           uniform(-half_extent_m, half_extent_m));
  }

  Eigen::Isometry3d pose() {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = rotation();
    X.translation() = position();
    return X;
  }

  EeSample ee_sample() {
    EeSample s;
    s.X_WL = pose();
    s.X_WR = pose();
    s.X_WH = pose();
    s.grip_left = uniform(0.0, 1.0);
    s.grip_right = uniform(0.0, 1.0);
    return s;
  }

 private:
  std::mt19937_64 rng_;
};

/// Largest absolute entry of the difference of two poses' 4x4 matrices.
inline double pose_error(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
}

/// Largest pose or grip error between two samples.
inline double sample_error(const EeSample& a, const EeSample& b) {
  double e = pose_error(a.X_WL, b.X_WL);
  e = std::max(e, pose_error(a.X_WR, b.X_WR));
  e = std::max(e, pose_error(a.X_WH, b.X_WH));
  e = std::max(e, std::abs(a.grip_left - b.grip_left));
  return std::max(e, std::abs(a.grip_right - b.grip_right));
}

/// Largest deviation of R from orthonormality (|R^T R - I|) and of det R from +1.
inline double so3_error(const Eigen::Matrix3d& R) {
  const double ortho =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return std::max(ortho, std::abs(R.determinant() - 1.0));
}

}  // namespace egomi::math::test_support
