// Body and head solvers: random reachable targets (FK of random configurations) solved to
// 1 mm / 0.01 rad, smooth trajectories tracked within the velocity bounds, unreachable
// targets give the closest reachable pose within limits without exception, seeds and
// previous solutions outside the bounds, non-finite input. Fixed seeds, printed on failure.
#include <gtest/gtest.h>

#include <random>

#include "ik_svc/body_solver.hpp"
#include "ik_svc/head_solver.hpp"
#include "services/math/se3.hpp"

namespace egomi::ik {
namespace {

const RobotScene& scene() {
  static const RobotScene s = RobotScene::load(RobotScene::default_scene_path());
  return s;
}

Eigen::VectorXd random_within(const IkSolver& solver, std::mt19937& rng) {
  Eigen::VectorXd q(solver.dof());
  for (int i = 0; i < solver.dof(); ++i) {
    q[i] = std::uniform_real_distribution<double>(solver.lower()[i], solver.upper()[i])(rng);
  }
  return q;
}

bool within_bounds(const IkSolver& s, const Eigen::VectorXd& q) {
  return q.allFinite() && (q.array() >= s.lower().array() - 1e-12).all() &&
         (q.array() <= s.upper().array() + 1e-12).all();
}

// Tests bound solves by evaluations and restarts, not by time, so that results do not
// depend on the machine's load (the time budget is measured by the benchmark).
constexpr double kNoTimeLimit_s = 10.0;

IkOptions random_target_options() {
  IkOptions o;
  o.w_smooth = 0.0;
  o.w_rest = 1e-4;
  o.max_restarts = 50;
  o.time_budget_s = kNoTimeLimit_s;
  return o;
}

IkOptions tracking_options() {
  IkOptions o;
  o.time_budget_s = kNoTimeLimit_s;
  return o;
}

TEST(BodySolverTest, RandomReachableTargetsAreSolvedFromTheMidLimitSeed) {
  const uint32_t seed = 101;
  BodySolver body(scene(), random_target_options());
  std::mt19937 rng(seed);
  const Eigen::VectorXd q_mid = body.solver().rest();
  int solved = 0;
  const int count = 100;
  for (int trial = 0; trial < count; ++trial) {
    const Eigen::VectorXd q_true = random_within(body.solver(), rng);
    const IkResult r = body.solve(scene().X_WL(q_true), scene().X_WR(q_true), q_mid, q_mid, 0.0);
    EXPECT_TRUE(within_bounds(body.solver(), r.q)) << "seed " << seed << " trial " << trial;
    if (!r.saturated) ++solved;
    if (!r.saturated) {
      EXPECT_LE(r.position_error_m[0], 1e-3);
      EXPECT_LE(r.rotation_error_rad[1], 1e-2);
    }
  }
  // 50 random restarts make this near certain; 2 % slack for the hardest poses.
  EXPECT_GE(solved, count * 98 / 100) << "seed " << seed;
}

TEST(HeadSolverTest, RandomReachableCameraTargetsAreSolvedForAnyTorsoPose) {
  const uint32_t seed = 202;
  HeadSolver head(scene(), random_target_options());
  BodySolver body(scene(), IkOptions{});
  std::mt19937 rng(seed);
  const Eigen::VectorXd q_mid = head.solver().rest();
  int solved = 0;
  const int count = 100;
  for (int trial = 0; trial < count; ++trial) {
    const Eigen::VectorXd q_torso = random_within(body.solver(), rng).head<kTorsoDof>();
    const Eigen::VectorXd q_true = random_within(head.solver(), rng);
    const IkResult r = head.solve(scene().X_WC(q_torso, q_true), q_torso, q_mid, q_mid, 0.0);
    EXPECT_TRUE(within_bounds(head.solver(), r.q));
    if (!r.saturated) ++solved;
    // The reported residual is the true one in the world frame.
    const Eigen::Isometry3d X_WC = scene().X_WC(q_torso, r.q);
    EXPECT_NEAR((X_WC.translation() - scene().X_WC(q_torso, q_true).translation()).norm(),
                r.position_error_m[0], 1e-9);
  }
  EXPECT_GE(solved, count * 98 / 100) << "seed " << seed;
}

TEST(BodySolverTest, SmoothTrajectoriesAreTrackedWithinTheVelocityBounds) {
  const uint32_t seed = 303;
  std::mt19937 rng(seed);
  BodySolver body(scene(), tracking_options());
  const double dt_s = 0.02;  // 50 Hz
  for (int traj = 0; traj < 5; ++traj) {
    // A reachable, smooth task-space path: FK of a smooth joint path between random poses.
    const Eigen::VectorXd qa = random_within(body.solver(), rng);
    const Eigen::VectorXd qb = qa + 0.3 * (random_within(body.solver(), rng) - qa);
    Eigen::VectorXd q_prev = qa;
    const int ticks = 150;
    for (int k = 1; k <= ticks; ++k) {
      const double s = 0.5 - 0.5 * std::cos(M_PI * k / ticks);
      const Eigen::VectorXd q_path = qa + s * (qb - qa);
      const IkResult r = body.solve(scene().X_WL(q_path), scene().X_WR(q_path), q_prev, q_prev, dt_s);
      ASSERT_TRUE(within_bounds(body.solver(), r.q));
      const Eigen::ArrayXd step = (r.q - q_prev).cwiseAbs().array();
      EXPECT_TRUE((step <= scene().body_velocity().array() * dt_s + 1e-12).all())
          << "velocity bound broken, seed " << seed << " traj " << traj << " tick " << k;
      EXPECT_LE(r.position_error_m[0], 1e-3) << "seed " << seed << " traj " << traj << " tick " << k;
      EXPECT_LE(r.position_error_m[1], 1e-3) << "seed " << seed << " traj " << traj << " tick " << k;
      EXPECT_LE(r.rotation_error_rad[0], 1e-2) << "seed " << seed << " traj " << traj << " tick " << k;
      EXPECT_LE(r.rotation_error_rad[1], 1e-2) << "seed " << seed << " traj " << traj << " tick " << k;
      q_prev = r.q;
    }
  }
}

TEST(BodySolverTest, UnreachableTargetsGiveTheClosestPoseWithinLimits) {
  const uint32_t seed = 404;
  std::mt19937 rng(seed);
  IkOptions options = random_target_options();
  options.max_restarts = 20;

  BodySolver body(scene(), options);
  const Eigen::VectorXd q_mid = body.solver().rest();
  Eigen::Isometry3d X_far = Eigen::Isometry3d::Identity();
  X_far.translation() = Eigen::Vector3d(2.5, 0.4, 1.2);  // metres beyond any reach
  Eigen::Isometry3d X_ok = scene().X_WR(q_mid);
  IkResult r;
  EXPECT_NO_THROW(r = body.solve(X_far, X_ok, q_mid, q_mid, 0.0));
  EXPECT_TRUE(r.saturated);
  EXPECT_TRUE(within_bounds(body.solver(), r.q));
  // No sampled configuration comes closer to the target than the answer (1 cm slack).
  double best_sampled_m = 1e9;
  for (int i = 0; i < 5000; ++i) {
    best_sampled_m = std::min(best_sampled_m,
                              (scene().X_WL(random_within(body.solver(), rng)).translation() -
                               X_far.translation()).norm());
  }
  EXPECT_LE(r.position_error_m[0], best_sampled_m + 0.01) << "seed " << seed;
  // Repeated ticks towards the unreachable target settle instead of shaking: the distance
  // to the target never grows by more than 0.1 mm from one tick to the next, and the
  // joints come to rest (steps below 1e-3 rad) within 500 ticks.
  BodySolver tracking(scene(), tracking_options());
  Eigen::VectorXd q = r.q;
  double last_error_m = r.position_error_m[0];
  int settled_at = -1;
  for (int k = 0; k < 500 && settled_at < 0; ++k) {
    const IkResult t = tracking.solve(X_far, X_ok, q, q, 0.02);
    EXPECT_TRUE(t.saturated);
    EXPECT_LE(t.position_error_m[0], last_error_m + 1e-4) << "seed " << seed << " tick " << k;
    if ((t.q - q).cwiseAbs().maxCoeff() < 1e-3) settled_at = k;
    last_error_m = t.position_error_m[0];
    q = t.q;
  }
  EXPECT_GE(settled_at, 0) << "still moving after 500 saturated ticks";
}

TEST(BodySolverTest, SeedsAndPreviousSolutionsOutsideTheBoundsAreClamped) {
  BodySolver body(scene(), tracking_options());
  const Eigen::VectorXd q_mid = body.solver().rest();
  // The answer lies 0.05 rad inside the upper bounds; the seed 1 rad outside them.
  const Eigen::VectorXd q_true = body.solver().upper() - Eigen::VectorXd::Constant(kBodyDof, 0.05);
  const Eigen::VectorXd outside = body.solver().upper() + Eigen::VectorXd::Constant(kBodyDof, 1.0);
  const Eigen::Isometry3d X_WL = scene().X_WL(q_true), X_WR = scene().X_WR(q_true);
  IkResult r;
  EXPECT_NO_THROW(r = body.solve(X_WL, X_WR, outside, q_mid, 0.0));
  EXPECT_TRUE(within_bounds(body.solver(), r.q));
  EXPECT_FALSE(r.saturated);
  EXPECT_NO_THROW(r = body.solve(X_WL, X_WR, outside, outside, 0.02));
  EXPECT_TRUE(within_bounds(body.solver(), r.q));
  const Eigen::VectorXd below = body.solver().lower() - Eigen::VectorXd::Constant(kBodyDof, 5.0);
  EXPECT_NO_THROW(r = body.solve(X_WL, X_WR, below, below, 0.02));
  EXPECT_TRUE(within_bounds(body.solver(), r.q));
}

TEST(BodySolverTest, NonFiniteInputHoldsTheClampedSeedAndReportsSaturation) {
  BodySolver body(scene(), IkOptions{});
  const Eigen::VectorXd q_mid = body.solver().rest();
  Eigen::Isometry3d X_nan = Eigen::Isometry3d::Identity();
  X_nan.translation().x() = std::nan("");
  const IkResult r = body.solve(X_nan, scene().X_WR(q_mid), q_mid, q_mid, 0.02);
  EXPECT_TRUE(r.saturated);
  EXPECT_EQ(r.q, q_mid);
  Eigen::VectorXd q_bad = q_mid;
  q_bad[3] = std::numeric_limits<double>::infinity();
  const IkResult r2 = body.solve(scene().X_WL(q_mid), scene().X_WR(q_mid), q_bad, q_mid, 0.02);
  EXPECT_TRUE(r2.saturated);
  EXPECT_TRUE(r2.q.allFinite());
  HeadSolver head(scene(), IkOptions{});
  const IkResult r3 = head.solve(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Constant(6, std::nan("")),
                                 head.solver().rest(), head.solver().rest(), 0.02);
  EXPECT_TRUE(r3.saturated);
  EXPECT_TRUE(r3.q.allFinite());
}

// The head solver with the driver's rate limits: a target far from the start (a quick look
// left) is approached with every joint's velocity within its limit and its change per tick
// within the acceleration limit times the tick, and it is reached in the end.
TEST(HeadSolverTest, RateLimitsBoundEveryTicksVelocityAndItsChange) {
  IkOptions options;
  options.time_budget_s = kNoTimeLimit_s;
  HeadSolver head(scene(), options);
  const Eigen::VectorXd v_max = Eigen::VectorXd::Constant(6, 3.0);
  const Eigen::VectorXd a_max = Eigen::VectorXd::Constant(6, 40.0);
  head.solver().set_rate_limits(v_max, a_max);
  const Eigen::VectorXd q_torso = scene().body_nominal().head<kTorsoDof>();
  Eigen::VectorXd q_goal = scene().neck_nominal();
  q_goal[5] += 1.2;  // the pan joint: a look to the side
  q_goal[3] -= 0.3;  // and down
  const Eigen::Isometry3d X_goal = scene().X_WC(q_torso, q_goal);
  const double dt_s = 0.02;
  Eigen::VectorXd q = scene().neck_nominal();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(6);
  IkResult r;
  for (int tick = 0; tick < 100; ++tick) {
    r = head.solve(X_goal, q_torso, q, q, dt_s, v);
    const Eigen::VectorXd v_new = (r.q - q) / dt_s;
    EXPECT_LE(v_new.cwiseAbs().maxCoeff(), 3.0 + 1e-9) << "tick " << tick;
    EXPECT_LE((v_new - v).cwiseAbs().maxCoeff(), 40.0 * dt_s + 1e-9) << "tick " << tick;
    v = v_new;
    q = r.q;
  }
  EXPECT_FALSE(r.saturated) << "position " << r.position_error_m[0] << " m, rotation " << r.rotation_error_rad[0];
  EXPECT_LT(v.cwiseAbs().maxCoeff(), 1e-2);  // at rest on the goal
}

TEST(IkSolverTest, AnalyticGradientMatchesFiniteDifferences) {
  const uint32_t seed = 505;
  std::mt19937 rng(seed);
  IkOptions options;
  options.w_rest = 0.3;
  options.w_smooth = 0.2;
  BodySolver body(scene(), options);
  IkSolver& solver = body.solver();
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q_target = random_within(solver, rng);
    const Eigen::VectorXd q = random_within(solver, rng);
    const Eigen::VectorXd q_prev = random_within(solver, rng);
    const std::vector<Eigen::Isometry3d> targets = {scene().X_WL(q_target), scene().X_WR(q_target)};
    Eigen::VectorXd grad(kBodyDof);
    solver.evaluate_at(targets, q, q_prev, &grad);
    const double h = 1e-6;
    for (int i = 0; i < kBodyDof; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const double fd = (solver.evaluate_at(targets, qp, q_prev, nullptr) -
                         solver.evaluate_at(targets, qm, q_prev, nullptr)) / (2 * h);
      EXPECT_NEAR(grad[i], fd, 1e-5 * std::max(1.0, std::abs(fd)))
          << "seed " << seed << " trial " << trial << " joint " << i;
    }
  }
}

}  // namespace
}  // namespace egomi::ik
