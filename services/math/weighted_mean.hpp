// Weighted mean of SE(3) poses, e.g. for temporal ensembling of overlapping action chunks:
// positions by the weighted linear mean, rotations by the chordal L2 mean (the rotation
// nearest in the Frobenius norm to sum w_i R_i). Pure function, thread-safe.
#pragma once

#include <vector>

#include <Eigen/Geometry>

namespace egomi::math {

/// The chordal mean is rejected when its SVD gap (s2 + d s3, see below) is below this
/// fraction of the largest singular value s1: the mean's sensitivity to the inputs grows
/// like 1 / gap, so below it the result is noise.
inline constexpr double kChordalMeanDegeneracyTolerance = 1e-6;

/// Weighted mean of poses X_i (all in the same frame). Weights are normalized internally,
/// so only their ratios matter; a weight of 0 drops a pose.
///   p = sum w_i p_i / sum w_i
///   R = argmin_{R in SO(3)} sum w_i |R - R_i|_F^2 = project_to_so3(sum w_i R_i / sum w_i)
/// With M = U S V^T and d = det(U V^T), the minimizer is unique iff s2 + d s3 > 0 (rank 2
/// with d = +1 is still fine). Otherwise, e.g. the identity and a rotation by pi with equal
/// weights, every rotation about one axis is a mean and MathError is thrown.
/// Throws MathError with a specific message for: no poses, a size mismatch, a negative or
/// non-finite weight, a non-finite pose, weights summing to zero, an ill-defined rotation.
Eigen::Isometry3d weighted_se3_mean(const std::vector<Eigen::Isometry3d>& poses,
                                    const std::vector<double>& weights);

}  // namespace egomi::math
