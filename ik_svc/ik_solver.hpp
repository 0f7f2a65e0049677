// IkSolver: bounded optimisation IK over n joints and one or more end-effector tasks, with
// NLopt (C API: result codes, never exceptions). Shared by the body solver (20 DoF, two
// TCPs) and the head solver (6 DoF, the camera).
//
// Cost (rad, m), weights on residuals as in PyRoki (each residual is multiplied by its
// weight, then squared):
//   sum_tasks |w_position (p* - p)|^2 + |w_rotation log(R* R^T)|^2
//   + |w_rest (q - q_rest)|^2 + |w_smooth (q - q_prev)|^2
// The pose error is the SE(3) log map taken on SO(3) x R^3 (rotation vector of the error
// in the task frame, translation error in metres): its gradient is exactly -J^T e with the
// geometric Jacobian, since e^T Jr^-1(e) = e^T. Bounds: joint limits shrunk by a margin,
// intersected with q_prev + v * dt for the velocities v allowed this tick: |v| <= the velocity
// limit and, when an acceleration limit and the previous velocity are given, |v - v_prev| <=
// acceleration limit * dt (dt = 0: limits only). The seed is clamped into the bounds (NLopt
// throws/fails on a seed outside them).
//
// Threading: one solve() at a time per instance (it owns scratch memory); instances are
// independent. solve() never throws and never returns NaN: when NLopt fails it returns the
// best point evaluated (or the clamped seed) with its residuals.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ik_svc/kinematic_chain.hpp"

namespace egomi::ik {

enum class IkAlgorithm { kLbfgs, kSlsqp };

struct IkTask {
  const KinematicChain* chain = nullptr;
  std::vector<int> q_index;         // solver index of each chain joint
  double w_position = 50.0;         // residual weight, 1/m
  double w_rotation = 10.0;         // residual weight, 1/rad
};

struct IkOptions {
  IkAlgorithm algorithm = IkAlgorithm::kLbfgs;
  double w_rest = 0.01;             // posture residual weight, 1/rad
  double w_smooth = 0.1;            // residual weight towards q_prev, 1/rad
  double limit_margin_rad = 0.01;   // kept clear of every finite limit
  double time_budget_s = 0.002;     // per solve, restarts included
  int max_evaluations = 400;        // per NLopt run
  int max_restarts = 0;             // random restarts when the first run misses tolerance
  double tolerance_position_m = 1e-3;   // "reached": saturated is false within both
  double tolerance_rotation_rad = 1e-2;
  double stop_position_m = 1e-5;    // an NLopt run stops once every task is this close
  double stop_rotation_rad = 1e-4;
  uint32_t seed = 1;                // restart RNG
};

struct IkResult {
  Eigen::VectorXd q;
  std::vector<double> position_error_m;   // per task
  std::vector<double> rotation_error_rad; // per task
  double cost = 0.0;
  bool saturated = false;   // some task is outside tolerance (out of reach or out of time)
  int evaluations = 0;
  int restarts = 0;
  int nlopt_result = 0;     // nlopt_result code of the last run
  double solve_time_s = 0.0;
};

class IkSolver {
 public:
  /// lower/upper (rad or m; infinite for continuous joints, clamped to +-2 pi) and velocity
  /// (>= 0; 0 means no velocity bound) have n entries. Aborts on inconsistent sizes.
  IkSolver(int n, std::vector<IkTask> tasks, Eigen::VectorXd lower, Eigen::VectorXd upper,
           Eigen::VectorXd velocity, IkOptions options);
  ~IkSolver();
  IkSolver(const IkSolver&) = delete;
  IkSolver& operator=(const IkSolver&) = delete;

  /// targets: one X_RE* per task in its chain's root frame. q_seed: the warm start; q_prev:
  /// the previous solution (smoothness and velocity bounds); dt_s: the tick (0: no
  /// velocity bound); v_prev_rad_s: the velocity of the previous solutions (n entries; empty:
  /// no acceleration bound this tick). Non-finite inputs give the clamped seed with
  /// saturated = true.
  IkResult solve(const std::vector<Eigen::Isometry3d>& targets, const Eigen::VectorXd& q_seed,
                 const Eigen::VectorXd& q_prev, double dt_s, const Eigen::VectorXd& v_prev_rad_s = {});

  /// Replaces the velocity limits and sets acceleration limits (n entries each, >= 0; 0: no
  /// bound on that joint), e.g. the motor driver's own, so that the solver never plans a
  /// motion the driver's interpolator would cut. Aborts on inconsistent sizes.
  void set_rate_limits(const Eigen::VectorXd& velocity_rad_s, const Eigen::VectorXd& acceleration_rad_s2);
  const Eigen::VectorXd& velocity_limits() const { return velocity_; }
  const Eigen::VectorXd& acceleration_limits() const { return acceleration_; }

  void set_rest(const Eigen::VectorXd& q_rest) { q_rest_ = q_rest; }
  const Eigen::VectorXd& rest() const { return q_rest_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const IkOptions& options() const { return options_; }
  int dof() const { return n_; }

  /// The cost at q (and its gradient when gradient is not null) for these targets and
  /// q_prev, outside any solve (tests and diagnostics).
  double evaluate_at(const std::vector<Eigen::Isometry3d>& targets, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& q_prev, Eigen::VectorXd* gradient);
  /// NLopt's objective (called during solve() only).
  double evaluate(const double* q, double* gradient);

 private:
  void bounds_for(const Eigen::VectorXd& q_prev, double dt_s, const Eigen::VectorXd& v_prev_rad_s);
  void task_errors(const Eigen::VectorXd& q, std::vector<double>& dp, std::vector<double>& dr) const;
  bool within(const std::vector<double>& dp, const std::vector<double>& dr, double tol_p,
              double tol_r) const;

  int n_;
  std::vector<IkTask> tasks_;
  Eigen::VectorXd lower_, upper_, velocity_, acceleration_, q_rest_;
  IkOptions options_;
  void* opt_ = nullptr;  // nlopt_opt, opaque to keep nlopt.h out of the header
  std::mt19937 rng_;
  // Per-solve state used by evaluate().
  const std::vector<Eigen::Isometry3d>* targets_ = nullptr;
  Eigen::VectorXd q_prev_, lb_, ub_, best_q_, scratch_q_;
  double best_cost_ = 0.0;
  int evaluations_ = 0;
  bool reached_stop_ = false;
  bool in_solve_ = false;
  std::vector<Eigen::VectorXd> chain_q_;
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> chain_J_;
};

}  // namespace egomi::ik
