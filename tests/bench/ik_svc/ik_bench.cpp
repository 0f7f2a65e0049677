// Benchmark `ik`: our NLopt solvers side by side with KDL's ChainIkSolverPos_NR_JL in the
// same run on the same targets. Random reachable targets (FK of uniform random
// configurations) solved from the mid-limit seed, and warm-started tracking of smooth
// trajectories (FK of smooth joint paths, 50 Hz). Success for both: the result's TCP within
// 1 mm and 0.01 rad of the target (checked with our FK). Chains: 7-DoF right arm (torso
// fixed), 20-DoF body (KDL has no two-tip chain solver: it runs the 13-DoF torso + right
// arm chain of the same targets), 6-DoF neck with the camera offset. Then the head-envelope
// rows: human head motions solved tick by tick as ik_svc's head thread does, the new head
// design beside the old one (head_envelope_bench.hpp).
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <time.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <random>

#include "ik_svc/body_solver.hpp"
#include "ik_svc/ik_solver.hpp"
#include "services/math/se3.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/bench/bench_options.hpp"
#include "tests/bench/ik_svc/head_envelope_bench.hpp"
#include "tests/unit/ik_svc/kdl_reference.hpp"

namespace egomi::ik {
namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  std::vector<double> ms;
  std::vector<double> cpu_ms;   // thread CPU time: separates preemption on a shared machine
  std::vector<double> evaluations;
  int solved = 0;
  double rate() const { return ms.empty() ? 0.0 : 100.0 * solved / static_cast<double>(ms.size()); }
};

bool reached(const Eigen::Isometry3d& X, const Eigen::Isometry3d& T) {
  return (X.translation() - T.translation()).norm() <= 1e-3 &&
         math::rotation_angle_rad(X.linear().transpose() * T.linear()) <= 1e-2;
}

// KDL's NR_JL on one chain: the same URDF path up to the last actuated joint's link, then
// the same fixed tip offset; the same limits (with our margin) and mid-limit seeds.
class KdlIk {
 public:
  KdlIk(const KinematicChain& ours, const urdf::ModelInterface& model, const Eigen::VectorXd& lower,
        const Eigen::VectorXd& upper)
      : chain_(testing::kdl_chain(model, ours.root_link(), ours.joints().back().child_link, ours.X_LE())),
        lo_(chain_.getNrOfJoints()), hi_(chain_.getNrOfJoints()), fk_(chain_), vel_(chain_),
        ik_(chain_, lo_, hi_, fk_, vel_, 100, 1e-5) {
    for (unsigned i = 0; i < chain_.getNrOfJoints(); ++i) {
      lo_(i) = lower[i];
      hi_(i) = upper[i];
    }
    ik_.setJointLimits(lo_, hi_);
  }
  Eigen::VectorXd solve(const Eigen::Isometry3d& X_target, const Eigen::VectorXd& seed) {
    KDL::JntArray q0(chain_.getNrOfJoints()), q(chain_.getNrOfJoints());
    for (unsigned i = 0; i < q0.rows(); ++i) q0(i) = seed[i];
    ik_.CartToJnt(q0, testing::to_kdl(X_target), q);
    Eigen::VectorXd out(q.rows());
    for (unsigned i = 0; i < q.rows(); ++i) out[i] = q(i);
    return out;
  }

 private:
  KDL::Chain chain_;
  KDL::JntArray lo_, hi_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::ChainIkSolverVel_pinv vel_;
  KDL::ChainIkSolverPos_NR_JL ik_;
};

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

Eigen::VectorXd uniform(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, std::mt19937& rng) {
  Eigen::VectorXd q(lo.size());
  for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  return q;
}

IkOptions random_options() {
  IkOptions o;
  o.w_smooth = 0.0;
  o.w_rest = 1e-4;
  o.max_restarts = 1000;
  o.time_budget_s = 0.005;  // TRAC-IK's published table uses a 5 ms limit
  return o;
}

// One chain: ours (IkSolver over `chain`, one task) and KDL, random targets then tracking.
struct ChainCase {
  std::string name;
  const KinematicChain* chain;
  const urdf::ModelInterface* model;
};

void run_single_chain(const ChainCase& c, int random_count, int trajectories, int ticks,
                      Stats& ours_random, Stats& kdl_random, Stats& ours_track, Stats& kdl_track) {
  const int n = c.chain->dof();
  Eigen::VectorXd lo(n), hi(n), vel(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = c.chain->joints()[static_cast<std::size_t>(i)].lower;
    hi[i] = c.chain->joints()[static_cast<std::size_t>(i)].upper;
    vel[i] = c.chain->joints()[static_cast<std::size_t>(i)].velocity;
  }
  std::vector<int> index(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) index[static_cast<std::size_t>(i)] = i;
  IkSolver random_solver(n, {IkTask{c.chain, index, 50.0, 10.0}}, lo, hi, vel, random_options());
  IkSolver track_solver(n, {IkTask{c.chain, index, 50.0, 10.0}}, lo, hi, vel, IkOptions{});
  const Eigen::VectorXd lo_m = random_solver.lower(), hi_m = random_solver.upper();
  KdlIk kdl(*c.chain, *c.model, lo_m, hi_m);
  const Eigen::VectorXd mid = random_solver.rest();
  std::mt19937 rng(7);
  std::vector<Eigen::Isometry3d> target(1);
  for (int k = 0; k < random_count; ++k) {
    target[0] = c.chain->forward_kinematics(uniform(lo_m, hi_m, rng));
    auto t0 = Clock::now();
    const IkResult r = random_solver.solve(target, mid, mid, 0.0);
    ours_random.ms.push_back(ms_since(t0));
    if (reached(c.chain->forward_kinematics(r.q), target[0])) ++ours_random.solved;
    t0 = Clock::now();
    const Eigen::VectorXd qk = kdl.solve(target[0], mid);
    kdl_random.ms.push_back(ms_since(t0));
    if (reached(c.chain->forward_kinematics(qk), target[0])) ++kdl_random.solved;
  }
  for (int t = 0; t < trajectories; ++t) {
    const Eigen::VectorXd qa = uniform(lo_m, hi_m, rng);
    const Eigen::VectorXd qb = qa + 0.3 * (uniform(lo_m, hi_m, rng) - qa);
    Eigen::VectorXd q_ours = qa, q_kdl = qa;
    for (int k = 1; k <= ticks; ++k) {
      const double s = 0.5 - 0.5 * std::cos(M_PI * k / ticks);
      target[0] = c.chain->forward_kinematics(qa + s * (qb - qa));
      const double c0 = thread_cpu_ms();
      auto t0 = Clock::now();
      const IkResult r = track_solver.solve(target, q_ours, q_ours, 0.02);
      ours_track.ms.push_back(ms_since(t0));
      ours_track.cpu_ms.push_back(thread_cpu_ms() - c0);
      ours_track.evaluations.push_back(r.evaluations);
      q_ours = r.q;
      if (reached(c.chain->forward_kinematics(r.q), target[0])) ++ours_track.solved;
      t0 = Clock::now();
      q_kdl = kdl.solve(target[0], q_kdl);
      kdl_track.ms.push_back(ms_since(t0));
      if (reached(c.chain->forward_kinematics(q_kdl), target[0])) ++kdl_track.solved;
    }
  }
}

void run_body(const RobotScene& scene, int random_count, int trajectories, int ticks, IkAlgorithm algorithm,
              Stats& ours_random, Stats& kdl_random, Stats& ours_track, Stats& kdl_track) {
  IkOptions ro = random_options();
  ro.algorithm = algorithm;
  IkOptions to;
  to.algorithm = algorithm;
  BodySolver random_solver(scene, ro);
  BodySolver track_solver(scene, to);
  const Eigen::VectorXd lo = random_solver.solver().lower(), hi = random_solver.solver().upper();
  const Eigen::VectorXd mid = random_solver.solver().rest();
  Eigen::VectorXd lo13(13), hi13(13);
  lo13 = RobotScene::side_q(lo, false);
  hi13 = RobotScene::side_q(hi, false);
  KdlIk kdl(scene.right_chain(), scene.body_model(), lo13, hi13);
  const Eigen::VectorXd mid13 = RobotScene::side_q(mid, false);
  std::mt19937 rng(11);
  for (int k = 0; k < random_count; ++k) {
    const Eigen::VectorXd q = uniform(lo, hi, rng);
    const Eigen::Isometry3d L = scene.X_WL(q), R = scene.X_WR(q);
    auto t0 = Clock::now();
    const IkResult r = random_solver.solve(L, R, mid, mid, 0.0);
    ours_random.ms.push_back(ms_since(t0));
    if (reached(scene.X_WL(r.q), L) && reached(scene.X_WR(r.q), R)) ++ours_random.solved;
    if (kdl_random.ms.size() < ours_random.ms.size() && random_count > 0) {
      t0 = Clock::now();
      const Eigen::VectorXd qk = kdl.solve(R, mid13);
      kdl_random.ms.push_back(ms_since(t0));
      if (reached(scene.right_chain().forward_kinematics(qk), R)) ++kdl_random.solved;
    }
  }
  for (int t = 0; t < trajectories; ++t) {
    const Eigen::VectorXd qa = uniform(lo, hi, rng);
    const Eigen::VectorXd qb = qa + 0.3 * (uniform(lo, hi, rng) - qa);
    Eigen::VectorXd q_ours = qa, q_kdl = RobotScene::side_q(qa, false);
    for (int k = 1; k <= ticks; ++k) {
      const double s = 0.5 - 0.5 * std::cos(M_PI * k / ticks);
      const Eigen::VectorXd q = qa + s * (qb - qa);
      const Eigen::Isometry3d L = scene.X_WL(q), R = scene.X_WR(q);
      const double c0 = thread_cpu_ms();
      auto t0 = Clock::now();
      const IkResult r = track_solver.solve(L, R, q_ours, q_ours, 0.02);
      ours_track.ms.push_back(ms_since(t0));
      ours_track.cpu_ms.push_back(thread_cpu_ms() - c0);
      ours_track.evaluations.push_back(r.evaluations);
      q_ours = r.q;
      if (reached(scene.X_WL(r.q), L) && reached(scene.X_WR(r.q), R)) ++ours_track.solved;
      t0 = Clock::now();
      q_kdl = kdl.solve(R, q_kdl);
      kdl_track.ms.push_back(ms_since(t0));
      if (reached(scene.right_chain().forward_kinematics(q_kdl), R)) ++kdl_track.solved;
    }
  }
}

void add_rows(bench::BenchReport& report, const std::string& name, const std::string& kdl_name,
              const Stats& ours, const Stats& kdl, const std::string& rate_target, double rate_min,
              const std::string& median_target, double median_max, const std::string& p99_target,
              double p99_max) {
  const double med = bench::percentile(ours.ms, 0.5), p99 = bench::percentile(ours.ms, 0.99);
  bench::BenchRow rate = bench::BenchRow::measured(name, "solve rate", ours.rate(), "%")
                             .against(kdl_name, kdl.rate());
  rate.ratio = ours.rate() / std::max(kdl.rate(), 1e-9);  // higher is better: ours / KDL
  if (!rate_target.empty()) rate = rate.with_target(rate_target, ours.rate() >= rate_min);
  report.add(rate);
  bench::BenchRow m = bench::BenchRow::measured(name, "median", med, "ms")
                          .against(kdl_name, bench::percentile(kdl.ms, 0.5));
  if (!median_target.empty()) m = m.with_target(median_target, med <= median_max);
  report.add(m);
  bench::BenchRow p = bench::BenchRow::measured(name, "p99", p99, "ms")
                          .against(kdl_name, bench::percentile(kdl.ms, 0.99));
  if (!p99_target.empty()) p = p.with_target(p99_target, p99 <= p99_max);
  report.add(p);
  if (!ours.cpu_ms.empty()) {
    report.add(bench::BenchRow::measured(name, "p99 CPU", bench::percentile(ours.cpu_ms, 0.99), "ms"));
    report.add(bench::BenchRow::measured(name, "max", bench::percentile(ours.ms, 1.0), "ms"));
    report.add(bench::BenchRow::measured(name, "p99 evaluations", bench::percentile(ours.evaluations, 0.99), ""));
  }
  report.add(bench::BenchRow::measured(name, "samples", static_cast<double>(ours.ms.size()), "solves"));
}

int run_all(const std::string& json_path, bool quick, bool head_envelope_only) {
  bench::BenchReport report("ik");
  if (head_envelope_only) {
    add_head_envelope_rows(report, quick);
    report.print_table();
    if (!json_path.empty()) report.write_json(json_path);
    return 0;
  }
  const RobotScene scene = RobotScene::load(RobotScene::default_scene_path());
  const int random_count = quick ? 300 : 10000;
  const int trajectories = quick ? 3 : 40;
  const int ticks = quick ? 100 : 250;
  const KinematicChain& right = scene.right_chain();
  const KinematicChain arm(scene.body_model(), "torso_link_5", right.joints().back().child_link, right.X_LE());
  {
    Stats a, b, c, d;
    run_single_chain({"arm7", &arm, &scene.body_model()}, random_count, trajectories, ticks, a, b, c, d);
    add_rows(report, "arm7 random", "KDL NR_JL arm7", a, b, ">= 99.5 %", 99.5, "<= 0.5 ms", 0.5, "", 0);
    add_rows(report, "arm7 tracking", "KDL NR_JL arm7", c, d, "", 0, "", 0, "", 0);
  }
  {
    Stats a, b, c, d;
    run_body(scene, random_count, trajectories, ticks, IkAlgorithm::kLbfgs, a, b, c, d);
    add_rows(report, "body20 random", "KDL NR_JL torso+arm13", a, b, "", 0, "", 0, "", 0);
    add_rows(report, "body20 tracking", "KDL NR_JL torso+arm13", c, d, "", 0, "<= 0.3 ms", 0.3,
             "<= 1 ms", 1.0);
  }
  {
    Stats a, b, c, d;  // the algorithm choice: SLSQP on the same tracking targets
    run_body(scene, 0, trajectories, ticks, IkAlgorithm::kSlsqp, a, b, c, d);
    add_rows(report, "body20 tracking SLSQP", "KDL NR_JL torso+arm13", c, d, "", 0, "", 0, "", 0);
  }
  {
    Stats a, b, c, d;
    run_single_chain({"neck6", &scene.neck_chain(), &scene.neck_model()}, random_count, trajectories, ticks,
                     a, b, c, d);
    add_rows(report, "neck6 random", "KDL NR_JL neck6", a, b, "", 0, "", 0, "", 0);
    add_rows(report, "neck6 tracking", "KDL NR_JL neck6", c, d, "", 0, "<= 0.1 ms", 0.1, "", 0);
  }
  add_head_envelope_rows(report, quick);
  report.print_table();
  if (!json_path.empty()) report.write_json(json_path);
  return 0;
}

}  // namespace
}  // namespace egomi::ik

int main(int argc, char** argv) {
  CLI::App app("Benchmark ik: our NLopt IK beside KDL ChainIkSolverPos_NR_JL", "ik");
  egomi::bench::BenchOptions options;
  egomi::bench::add_bench_options(app, options);
  bool head_envelope_only = false;
  app.add_flag("--head-envelope-only", head_envelope_only, "only the head-envelope rows");
  CLI11_PARSE(app, argc, argv);
  try {
    return egomi::ik::run_all(options.json_path, options.quick, head_envelope_only);
  } catch (const std::exception& e) {  // unwinds, so the old-design scene's temporary folder goes
    std::fprintf(stderr, "egomi_bench_ik: %s\n", e.what());
    return 1;
  }
}
