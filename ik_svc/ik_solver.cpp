// IkSolver: cost, analytic gradient, bounds, NLopt runs with restarts and a time budget.
#include "ik_svc/ik_solver.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "services/math/se3.hpp"

namespace egomi::ik {
namespace {

constexpr double kContinuousRange = 2.0 * M_PI;

double objective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  return static_cast<IkSolver*>(data)->evaluate(x, grad);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

IkSolver::IkSolver(int n, std::vector<IkTask> tasks, Eigen::VectorXd lower, Eigen::VectorXd upper,
                   Eigen::VectorXd velocity, IkOptions options)
    : n_(n), tasks_(std::move(tasks)), lower_(std::move(lower)), upper_(std::move(upper)),
      velocity_(std::move(velocity)), options_(options), rng_(options.seed) {
  if (lower_.size() != n || upper_.size() != n || velocity_.size() != n) {
    std::fprintf(stderr, "IkSolver: limits must have %d entries\n", n);
    std::abort();
  }
  acceleration_ = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(lower_[i])) lower_[i] = -kContinuousRange;
    if (!std::isfinite(upper_[i])) upper_[i] = kContinuousRange;
    const double margin = std::min(options_.limit_margin_rad, 0.25 * (upper_[i] - lower_[i]));
    lower_[i] += margin;
    upper_[i] -= margin;
  }
  for (const IkTask& t : tasks_) {
    if (t.chain == nullptr || static_cast<int>(t.q_index.size()) != t.chain->dof()) {
      std::fprintf(stderr, "IkSolver: task index map does not match its chain\n");
      std::abort();
    }
    chain_q_.emplace_back(t.chain->dof());
    chain_J_.emplace_back(6, t.chain->dof());
  }
  q_rest_ = 0.5 * (lower_ + upper_);
  const nlopt_algorithm algorithm =
      options_.algorithm == IkAlgorithm::kSlsqp ? NLOPT_LD_SLSQP : NLOPT_LD_LBFGS;
  nlopt_opt opt = nlopt_create(algorithm, static_cast<unsigned>(n));
  nlopt_set_min_objective(opt, objective, this);
  // LD_LBFGS's default storage makes each call take milliseconds (PROTOCOLS.md §7).
  nlopt_set_vector_storage(opt, 10);
  nlopt_set_maxeval(opt, options_.max_evaluations);
  nlopt_set_ftol_abs(opt, 1e-14);
  nlopt_set_xtol_abs1(opt, 1e-10);
  opt_ = opt;
  lb_.resize(n);
  ub_.resize(n);
  best_q_.resize(n);
  scratch_q_.resize(n);
  q_prev_.resize(n);
}

IkSolver::~IkSolver() { nlopt_destroy(static_cast<nlopt_opt>(opt_)); }

void IkSolver::set_rate_limits(const Eigen::VectorXd& velocity_rad_s, const Eigen::VectorXd& acceleration_rad_s2) {
  if (velocity_rad_s.size() != n_ || acceleration_rad_s2.size() != n_) {
    std::fprintf(stderr, "IkSolver: rate limits must have %d entries\n", n_);
    std::abort();
  }
  velocity_ = velocity_rad_s.cwiseMax(0.0);
  acceleration_ = acceleration_rad_s2.cwiseMax(0.0);
}

void IkSolver::bounds_for(const Eigen::VectorXd& q_prev, double dt_s, const Eigen::VectorXd& v_prev_rad_s) {
  const bool have_v_prev = v_prev_rad_s.size() == n_ && v_prev_rad_s.allFinite();
  for (int i = 0; i < n_; ++i) {
    lb_[i] = lower_[i];
    ub_[i] = upper_[i];
    if (dt_s > 0.0 && velocity_[i] > 0.0) {
      const double center = std::clamp(q_prev[i], lower_[i], upper_[i]);
      double v_lo = -velocity_[i];
      double v_hi = velocity_[i];
      if (have_v_prev && acceleration_[i] > 0.0) {
        const double v0 = std::clamp(v_prev_rad_s[i], -velocity_[i], velocity_[i]);
        v_lo = std::max(v_lo, v0 - acceleration_[i] * dt_s);
        v_hi = std::min(v_hi, v0 + acceleration_[i] * dt_s);
      }
      // Never empty: a joint pushed past a limit by its previous velocity stops on the limit.
      lb_[i] = std::clamp(center + v_lo * dt_s, lower_[i], upper_[i]);
      ub_[i] = std::clamp(center + v_hi * dt_s, lower_[i], upper_[i]);
    }
  }
}

double IkSolver::evaluate(const double* x, double* grad) {
  const Eigen::Map<const Eigen::VectorXd> q(x, n_);
  double cost = 0.0;
  if (grad != nullptr) std::fill(grad, grad + n_, 0.0);
  bool all_within = true;
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    const IkTask& task = tasks_[t];
    for (std::size_t k = 0; k < task.q_index.size(); ++k) {
      chain_q_[t][static_cast<Eigen::Index>(k)] = q[task.q_index[k]];
    }
    Eigen::Isometry3d X_RE;
    task.chain->forward_kinematics_and_jacobian(chain_q_[t], X_RE, chain_J_[t]);
    const Eigen::Isometry3d& X_RT = (*targets_)[t];
    const Eigen::Vector3d dp = X_RT.translation() - X_RE.translation();
    const Eigen::Vector3d dr = math::log_so3(X_RT.linear() * X_RE.linear().transpose());
    const double wp2 = task.w_position * task.w_position, wr2 = task.w_rotation * task.w_rotation;
    cost += wp2 * dp.squaredNorm() + wr2 * dr.squaredNorm();
    all_within = all_within && dp.norm() <= options_.stop_position_m &&
                 dr.norm() <= options_.stop_rotation_rad;
    if (grad != nullptr) {
      const Eigen::VectorXd g = -2.0 * (wr2 * chain_J_[t].topRows<3>().transpose() * dr +
                                        wp2 * chain_J_[t].bottomRows<3>().transpose() * dp);
      for (std::size_t k = 0; k < task.q_index.size(); ++k) grad[task.q_index[k]] += g[static_cast<Eigen::Index>(k)];
    }
  }
  const double w_rest2 = options_.w_rest * options_.w_rest;
  const double w_smooth2 = options_.w_smooth * options_.w_smooth;
  for (int i = 0; i < n_; ++i) {
    const double a = q[i] - q_rest_[i];
    const double b = q[i] - q_prev_[i];
    cost += w_rest2 * a * a + w_smooth2 * b * b;
    if (grad != nullptr) grad[i] += 2.0 * (w_rest2 * a + w_smooth2 * b);
  }
  ++evaluations_;
  if (std::isfinite(cost) && cost < best_cost_) {
    best_cost_ = cost;
    best_q_ = q;
  }
  if (all_within && in_solve_ && !reached_stop_) {
    reached_stop_ = true;
    nlopt_force_stop(static_cast<nlopt_opt>(opt_));
  }
  return std::isfinite(cost) ? cost : HUGE_VAL;
}

double IkSolver::evaluate_at(const std::vector<Eigen::Isometry3d>& targets, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& q_prev, Eigen::VectorXd* gradient) {
  targets_ = &targets;
  q_prev_ = q_prev;
  if (gradient != nullptr) gradient->resize(n_);
  const double cost = evaluate(q.data(), gradient != nullptr ? gradient->data() : nullptr);
  targets_ = nullptr;
  return cost;
}

void IkSolver::task_errors(const Eigen::VectorXd& q, std::vector<double>& dp, std::vector<double>& dr) const {
  dp.assign(tasks_.size(), 0.0);
  dr.assign(tasks_.size(), 0.0);
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    Eigen::VectorXd qc(tasks_[t].chain->dof());
    for (std::size_t k = 0; k < tasks_[t].q_index.size(); ++k) qc[static_cast<Eigen::Index>(k)] = q[tasks_[t].q_index[k]];
    const Eigen::Isometry3d X_RE = tasks_[t].chain->forward_kinematics(qc);
    const Eigen::Isometry3d& X_RT = (*targets_)[t];
    dp[t] = (X_RT.translation() - X_RE.translation()).norm();
    dr[t] = math::rotation_angle_rad(X_RT.linear() * X_RE.linear().transpose());
  }
}

bool IkSolver::within(const std::vector<double>& dp, const std::vector<double>& dr, double tol_p,
                      double tol_r) const {
  for (std::size_t t = 0; t < dp.size(); ++t) {
    if (!(dp[t] <= tol_p && dr[t] <= tol_r)) return false;
  }
  return true;
}

IkResult IkSolver::solve(const std::vector<Eigen::Isometry3d>& targets, const Eigen::VectorXd& q_seed,
                         const Eigen::VectorXd& q_prev, double dt_s, const Eigen::VectorXd& v_prev_rad_s) {
  const auto t0 = std::chrono::steady_clock::now();
  IkResult result;
  const bool inputs_ok = targets.size() == tasks_.size() && q_seed.size() == n_ &&
                         q_prev.size() == n_ && q_seed.allFinite() && q_prev.allFinite() &&
                         std::isfinite(dt_s) &&
                         std::all_of(targets.begin(), targets.end(),
                                     [](const Eigen::Isometry3d& X) { return math::is_finite(X); });
  q_prev_ = inputs_ok ? q_prev : q_rest_;
  bounds_for(q_prev_, inputs_ok ? dt_s : 0.0, v_prev_rad_s);
  scratch_q_ = (inputs_ok ? q_seed : q_prev_).cwiseMax(lb_).cwiseMin(ub_);
  if (!inputs_ok) {
    result.q = scratch_q_;
    result.saturated = true;
    result.position_error_m.assign(tasks_.size(), HUGE_VAL);
    result.rotation_error_rad.assign(tasks_.size(), HUGE_VAL);
    result.solve_time_s = seconds_since(t0);
    return result;
  }
  targets_ = &targets;
  nlopt_opt opt = static_cast<nlopt_opt>(opt_);
  nlopt_set_lower_bounds(opt, lb_.data());
  nlopt_set_upper_bounds(opt, ub_.data());
  evaluations_ = 0;
  in_solve_ = true;
  best_cost_ = HUGE_VAL;
  best_q_ = scratch_q_;
  std::vector<double> dp, dr;
  for (int run = 0; run <= options_.max_restarts; ++run) {
    const double remaining_s = options_.time_budget_s - seconds_since(t0);
    if (remaining_s <= 0.0 && run > 0) break;
    if (run > 0) {
      for (int i = 0; i < n_; ++i) {
        scratch_q_[i] = std::uniform_real_distribution<double>(lb_[i], ub_[i])(rng_);
      }
      ++result.restarts;
    }
    nlopt_set_maxtime(opt, std::max(remaining_s, 1e-5));
    reached_stop_ = false;
    double f = 0.0;
    result.nlopt_result = static_cast<int>(nlopt_optimize(opt, scratch_q_.data(), &f));
    // Any outcome (success, roundoff-limited, forced stop, failure) keeps best_q_.
    task_errors(best_q_, dp, dr);
    if (within(dp, dr, options_.tolerance_position_m, options_.tolerance_rotation_rad)) break;
  }
  result.q = best_q_.cwiseMax(lb_).cwiseMin(ub_);
  task_errors(result.q, dp, dr);
  result.position_error_m = dp;
  result.rotation_error_rad = dr;
  result.cost = best_cost_;
  result.saturated = !within(dp, dr, options_.tolerance_position_m, options_.tolerance_rotation_rad);
  result.evaluations = evaluations_;
  result.solve_time_s = seconds_since(t0);
  targets_ = nullptr;
  in_solve_ = false;
  return result;
}

}  // namespace egomi::ik
