// JointJumpGuard: rejects a solution that moves any joint farther than max_step_rad from the
// last command in one tick (a leap to another redundant branch, a wrist flip). With the
// solver's velocity bounds centred on the last command a solution cannot exceed
// velocity * dt per joint, so at the default 50 Hz this guard is the second line: it
// fires when velocity limits are missing (0 in a URDF), dt is large, or the bounds were
// centred elsewhere (a restart of the service from measured joints).
//
// Threading: stateless after construction; accept() is const and safe from any thread.
#pragma once

#include <Eigen/Core>

namespace egomi::ik {

class JointJumpGuard {
 public:
  explicit JointJumpGuard(double max_step_rad) : max_step_rad_(max_step_rad) {}
  /// True when q_new is finite, has q_last's size and no joint moves more than the limit.
  bool accept(const Eigen::VectorXd& q_new, const Eigen::VectorXd& q_last) const;
  double max_step_rad() const { return max_step_rad_; }

 private:
  double max_step_rad_;
};

}  // namespace egomi::ik
