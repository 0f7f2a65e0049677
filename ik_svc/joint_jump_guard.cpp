// JointJumpGuard: the per-tick joint step check.
#include "ik_svc/joint_jump_guard.hpp"

namespace egomi::ik {

bool JointJumpGuard::accept(const Eigen::VectorXd& q_new, const Eigen::VectorXd& q_last) const {
  if (q_new.size() != q_last.size() || !q_new.allFinite()) return false;
  if (q_new.size() == 0) return true;
  return (q_new - q_last).cwiseAbs().maxCoeff() <= max_step_rad_;
}

}  // namespace egomi::ik
