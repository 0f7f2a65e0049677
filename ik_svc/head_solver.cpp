// HeadSolver: camera target re-expressed in the neck base, one task on the neck chain.
#include "ik_svc/head_solver.hpp"

namespace egomi::ik {

HeadSolver::HeadSolver(const RobotScene& scene, const IkOptions& options, double w_position,
                       double w_rotation)
    : scene_(scene),
      solver_(kNeckDof, {IkTask{&scene.neck_chain(), {0, 1, 2, 3, 4, 5}, w_position, w_rotation}},
              scene.neck_lower(), scene.neck_upper(), scene.neck_velocity(), options),
      targets_(1) {
  solver_.set_rest(scene.neck_nominal());
}

IkResult HeadSolver::solve(const Eigen::Isometry3d& X_WC_target, const Eigen::VectorXd& q_torso,
                           const Eigen::VectorXd& q_seed, const Eigen::VectorXd& q_prev, double dt_s,
                           const Eigen::VectorXd& v_prev_rad_s) {
  if (q_torso.size() != kTorsoDof || !q_torso.allFinite()) {
    targets_[0].matrix().setConstant(std::nan(""));  // rejected by IkSolver: seed held, saturated
  } else {
    targets_[0] = scene_.X_WN(q_torso).inverse() * X_WC_target;
  }
  return solver_.solve(targets_, q_seed, q_prev, dt_s, v_prev_rad_s);
}

}  // namespace egomi::ik
