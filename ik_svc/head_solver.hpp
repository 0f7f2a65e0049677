// HeadSolver: the 6-DoF neck, target the head camera pose X_WC* in the world frame. The
// target is expressed in the neck base frame N through torso forward kinematics,
// X_NC* = X_WN(q_torso)^-1 X_WC*, where q_torso is the body solver's latest torso solution
// or the measured torso joints (the caller chooses; ik_svc's `head.torso_source`). The
// camera offset X_FC is part of the neck chain, so the flange pose follows from it. The
// rest posture is the scene's nominal neck posture q_nom (docs/ik_svc.md: the neck is well
// conditioned there and the camera looks forward), not the middle of the limits.
//
// Threading: one solve() at a time (control thread only). Never throws from solve().
#pragma once

#include "ik_svc/ik_solver.hpp"
#include "ik_svc/robot_scene.hpp"

namespace egomi::ik {

class HeadSolver {
 public:
  /// The scene must outlive the solver.
  // Rotation first: where the camera looks matters more than where it is (docs/ik_svc.md).
  static constexpr double kDefaultWPosition = 20.0;
  static constexpr double kDefaultWRotation = 40.0;

  HeadSolver(const RobotScene& scene, const IkOptions& options, double w_position = kDefaultWPosition,
             double w_rotation = kDefaultWRotation);

  /// X_WC*: target camera pose in W; q_torso (6); q_seed, q_prev (6); dt_s and v_prev_rad_s
  /// (6, or empty) as IkSolver.
  IkResult solve(const Eigen::Isometry3d& X_WC_target, const Eigen::VectorXd& q_torso,
                 const Eigen::VectorXd& q_seed, const Eigen::VectorXd& q_prev, double dt_s,
                 const Eigen::VectorXd& v_prev_rad_s = {});

  IkSolver& solver() { return solver_; }

 private:
  const RobotScene& scene_;
  IkSolver solver_;
  std::vector<Eigen::Isometry3d> targets_;
};

}  // namespace egomi::ik
