// Weighted SE(3) mean (linear positions, chordal rotations): see weighted_mean.hpp.
#include "services/math/weighted_mean.hpp"

#include <cmath>
#include <cstddef>
#include <sstream>

#include "services/math/math_error.hpp"
#include "services/math/se3.hpp"

namespace egomi::math {
namespace {

template <typename... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  std::ostringstream msg;
  msg << "weighted_se3_mean: ";
  (msg << ... << parts);
  throw MathError(msg.str());
}

double checked_weight_sum(const std::vector<Eigen::Isometry3d>& poses,
                          const std::vector<double>& weights) {
  if (poses.empty()) fail("no poses");
  if (poses.size() != weights.size()) {
    fail(poses.size(), " poses but ", weights.size(), " weights");
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i])) fail("weight[", i, "] is not finite");
    if (weights[i] < 0.0) fail("weight[", i, "] = ", weights[i], " is negative");
    if (!is_finite(poses[i])) fail("pose[", i, "] is not finite");
    sum += weights[i];
  }
  if (!(sum > 0.0)) fail("weights sum to zero");
  if (!std::isfinite(sum)) fail("weights sum overflows");
  return sum;
}

}  // namespace

Eigen::Isometry3d weighted_se3_mean(const std::vector<Eigen::Isometry3d>& poses,
                                    const std::vector<double>& weights) {
  const double sum = checked_weight_sum(poses, weights);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double w = weights[i] / sum;
    p += w * poses[i].translation();
    M += w * poses[i].linear();
  }
  const So3Projection projection = project_to_so3_with_svd(M);
  const Eigen::Vector3d& s = projection.singular_values;
  const double gap = s(1) + projection.det_sign * s(2);
  if (!(gap > kChordalMeanDegeneracyTolerance * s(0)) ||
      s(0) < kChordalMeanDegeneracyTolerance) {
    fail("rotation mean ill-defined (singular values of sum w_i R_i: ", s(0), ", ", s(1), ", ",
         s(2), "; the rotations cancel)");
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = projection.R;
  X.translation() = p;
  return X;
}

}  // namespace egomi::math
