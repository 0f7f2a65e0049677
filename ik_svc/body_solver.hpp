// BodySolver: torso (6) + left arm (7) + right arm (7) = 20 DoF, targets the left and right
// TCP poses in the world frame W. One IkSolver with two tasks over RobotScene's chains.
// q layout: [torso 0-5, left arm 6-12, right arm 13-19] (robot_scene.hpp). The rest posture
// is the scene's nominal body posture: with the middle of the limits the torso drifted towards
// it through the arms' null space while the hands held their targets, and carried the neck
// base (and the head camera) away from the head's target.
//
// Threading: one solve() at a time (control thread only). Never throws from solve().
#pragma once

#include "ik_svc/ik_solver.hpp"
#include "ik_svc/robot_scene.hpp"

namespace egomi::ik {

class BodySolver {
 public:
  /// The scene must outlive the solver. w_*: pose weights per TCP.
  BodySolver(const RobotScene& scene, const IkOptions& options, double w_position = 50.0,
             double w_rotation = 10.0);

  /// X_WL*, X_WR*: target TCP poses; q_seed (20): warm start (clamped into the bounds);
  /// q_prev (20): previous solution; dt_s: tick length for the velocity bounds (0: none).
  IkResult solve(const Eigen::Isometry3d& X_WL_target, const Eigen::Isometry3d& X_WR_target,
                 const Eigen::VectorXd& q_seed, const Eigen::VectorXd& q_prev, double dt_s);

  IkSolver& solver() { return solver_; }

 private:
  static std::vector<IkTask> make_tasks(const RobotScene& scene, double w_position, double w_rotation);

  IkSolver solver_;
  std::vector<Eigen::Isometry3d> targets_;
};

}  // namespace egomi::ik
