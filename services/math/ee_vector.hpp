// The 29-D end-effector vector of the policy interface (paper, Sec. "Policy Interface"):
// left hand, right hand and head poses plus both grippers, packed as the model reads them.
// Pure functions, thread-safe.
//
// | index | 0-5   | 6-8  | 9    | 10-15 | 16-18 | 19   | 20-25 | 26-28 |
// |-------|-------|------|------|-------|-------|------|-------|-------|
// | field | r6 L  | p3 L | g L  | r6 R  | p3 R  | g R  | r6 H  | p3 H  |
//
// r6 is rot6d in the configured layout (rot6d.hpp), p3 a position in metres, g a gripper
// closure (0 open .. 1 closed). A chunk of H steps is an H x 29 matrix, one row per step.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "services/math/rot6d.hpp"

namespace egomi::math {

inline constexpr int kLeftRot6d = 0;
inline constexpr int kLeftPos = 6;
inline constexpr int kLeftGrip = 9;
inline constexpr int kRightRot6d = 10;
inline constexpr int kRightPos = 16;
inline constexpr int kRightGrip = 19;
inline constexpr int kHeadRot6d = 20;
inline constexpr int kHeadPos = 26;
inline constexpr int kEeDim = 29;

using EeVector = Eigen::Matrix<double, kEeDim, 1>;
/// H x 29, one row per step of an action chunk.
using EeChunk = Eigen::Matrix<double, Eigen::Dynamic, kEeDim, Eigen::RowMajor>;

/// Poses of the left hand L, right hand R and head H in a frame W, and gripper closures
/// (0 open .. 1 closed, not clamped here). In the relative forms (relative.hpp) the same
/// fields hold poses in other frames; each function says which.
struct EeSample {
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  double grip_left = 0.0;
  double grip_right = 0.0;
};

/// True when every pose entry and both grips are finite.
bool is_finite(const EeSample& sample);

/// Packs a sample. Throws MathError if any pose or grip is non-finite.
EeVector pack_ee(const EeSample& sample, Rot6dLayout layout = kDefaultRot6dLayout);

/// Unpacks a vector; each rotation is re-orthonormalized by decode_rot6d. Throws
/// MathError naming the field on a non-finite entry or a degenerate rot6d.
EeSample unpack_ee(const EeVector& v, Rot6dLayout layout = kDefaultRot6dLayout);

/// Row k of the result is pack_ee(samples[k]).
EeChunk pack_ee_chunk(const std::vector<EeSample>& samples,
                      Rot6dLayout layout = kDefaultRot6dLayout);

/// Element k of the result is unpack_ee(row k). Errors name the row.
std::vector<EeSample> unpack_ee_chunk(const EeChunk& chunk,
                                      Rot6dLayout layout = kDefaultRot6dLayout);

}  // namespace egomi::math
