// BodySolver: the two TCP tasks over the shared torso joints.
#include "ik_svc/body_solver.hpp"

namespace egomi::ik {

std::vector<IkTask> BodySolver::make_tasks(const RobotScene& scene, double w_position, double w_rotation) {
  IkTask left{&scene.left_chain(), {}, w_position, w_rotation};
  IkTask right{&scene.right_chain(), {}, w_position, w_rotation};
  for (int i = 0; i < kTorsoDof; ++i) {
    left.q_index.push_back(i);
    right.q_index.push_back(i);
  }
  for (int i = 0; i < kArmDof; ++i) {
    left.q_index.push_back(kLeftArmOffset + i);
    right.q_index.push_back(kRightArmOffset + i);
  }
  return {left, right};
}

BodySolver::BodySolver(const RobotScene& scene, const IkOptions& options, double w_position,
                       double w_rotation)
    : solver_(kBodyDof, make_tasks(scene, w_position, w_rotation), scene.body_lower(),
              scene.body_upper(), scene.body_velocity(), options),
      targets_(2) {
  solver_.set_rest(scene.body_nominal());
}

IkResult BodySolver::solve(const Eigen::Isometry3d& X_WL_target, const Eigen::Isometry3d& X_WR_target,
                           const Eigen::VectorXd& q_seed, const Eigen::VectorXd& q_prev, double dt_s) {
  targets_[0] = X_WL_target;
  targets_[1] = X_WR_target;
  return solver_.solve(targets_, q_seed, q_prev, dt_s);
}

}  // namespace egomi::ik
