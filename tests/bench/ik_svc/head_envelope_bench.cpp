// The "head envelope" rows of benchmark `ik`: human head trajectories about a neck pivot,
// solved tick by tick as ik_svc's head thread does, new head design beside the old one.
#include "tests/bench/ik_svc/head_envelope_bench.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ik_svc/head_solver.hpp"
#include "ik_svc/joint_jump_guard.hpp"
#include "ik_svc/neck_rate_limits.hpp"
#include "ik_svc/robot_scene.hpp"
#include "services/config/config_file.hpp"
#include "services/math/se3.hpp"
#include "services/motors/chain_config.hpp"
#include "tests/bench/ik_svc/head_trajectory.hpp"
#include "tests/support/temp_dir.hpp"

namespace egomi::ik {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDeg = M_PI / 180.0;
constexpr double kRate_hz = kHeadTrajectoryRate_hz;  // the service's rate
// Conditioning: the Jacobian's rotation rows times this length, so both blocks are in m/rad
// (about the eye's distance from the neck pivot, 0.114 m).
constexpr double kRotationLength_m = 0.1;
// A joint closer than this to a bound of its tick is "at the bound" (diagnostics).
constexpr double kAtBound_rad = 1e-7;
// ik_svc's default joint_jump_rad (the head weights are HeadSolver's defaults).
constexpr double kJointJump_rad = 0.3;
// The old head design (before issue 15): its mount X_FC and weights.
constexpr const char* kOldCameraMount = "X_FC: {xyz: [0.0, 0.0, 0.03], rpy: [0.0, -1.5707963267948966, 0.0]}";
constexpr double kOldWPosition = 50.0;
constexpr double kOldWRotation = 10.0;
// Targets of issue 15.
constexpr double kSaturationMax_pct = 2.0;
constexpr double kRotationP95Max_deg = 2.0;
constexpr double kPositionP95Max_mm = 10.0;

// The service's head options (ik_service.cpp read_solver with the head defaults, 50 Hz).
IkOptions service_head_options() {
  IkOptions o;
  o.algorithm = IkAlgorithm::kLbfgs;
  o.w_rest = 0.01;
  o.w_smooth = 0.1;
  o.limit_margin_rad = 0.02;
  o.time_budget_s = 0.2 / kRate_hz;
  o.max_evaluations = 300;
  o.tolerance_position_m = 1e-3;
  o.tolerance_rotation_rad = 1e-2;
  return o;
}

// The neck's rate limits from the neck driver's shipped chain, as ik_svc reads them.
NeckRateLimits shipped_neck_rate_limits(const RobotScene& scene, const std::filesystem::path& path) {
  const config::ConfigFile file = config::ConfigFile::load(path);
  return neck_rate_limits(scene, motors::read_chain_config(file.section("neck_driver").child("chains").child("neck"), "neck"));
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The shipped scene with the old head design: the camera along the flange axis and the
// neck's nominal posture at mid-limits. Everything else (body, mount) stays as shipped.
std::string old_design_scene_text(const std::string& shipped, const Eigen::VectorXd& q_mid_rad) {
  std::istringstream in(shipped);
  std::string line, out;
  bool in_neck = false;
  int mounts = 0, nominals = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') in_neck = line.rfind("neck:", 0) == 0;
    const std::size_t first = line.find_first_not_of(' ');
    const std::string indent = first == std::string::npos ? "" : line.substr(0, first);
    const std::string text = first == std::string::npos ? "" : line.substr(first);
    if (in_neck && text.rfind("X_FC:", 0) == 0) {
      line = indent + kOldCameraMount;
      ++mounts;
    } else if (in_neck && text.rfind("q_nominal_rad:", 0) == 0) {
      line = indent + "q_nominal_rad: [";
      for (int i = 0; i < q_mid_rad.size(); ++i) {
        char value[32];
        std::snprintf(value, sizeof(value), "%s%.17g", i == 0 ? "" : ", ", q_mid_rad[i]);
        line += value;
      }
      line += "]";
      ++nominals;
    }
    out += line + "\n";
  }
  if (mounts != 1 || nominals != 1) {
    throw std::runtime_error("the shipped scene has no single neck X_FC and q_nominal_rad line to replace");
  }
  return out;
}

// How close the old design comes to the new design's nominal camera pose: the rotation (rad)
// and position (m) errors of the lowest-cost solve among 20 from random seeds, no rate bounds.
std::pair<double, double> old_design_reach_of(const RobotScene& old_scene, const Eigen::Isometry3d& X_WC0,
                                              const Eigen::VectorXd& q_torso) {
  IkOptions cold = service_head_options();
  cold.w_smooth = 0.0;
  cold.time_budget_s = 0.05;
  cold.max_evaluations = 2000;
  HeadSolver solver(old_scene, cold, kOldWPosition, kOldWRotation);
  std::mt19937 rng(3);
  std::pair<double, double> best{HUGE_VAL, HUGE_VAL};
  double best_cost = HUGE_VAL;
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd seed(kNeckDof);
    for (int j = 0; j < kNeckDof; ++j) {
      seed[j] = std::uniform_real_distribution<double>(solver.solver().lower()[j], solver.solver().upper()[j])(rng);
    }
    const IkResult r = solver.solve(X_WC0, q_torso, seed, seed, 0.0);
    if (r.cost < best_cost) {
      best_cost = r.cost;
      best = {r.rotation_error_rad[0], r.position_error_m[0]};
    }
  }
  return best;
}

// One head design under test.
struct HeadDesign {
  std::string name;
  const RobotScene* scene = nullptr;
  HeadSolver* solver = nullptr;
  Eigen::VectorXd q_start;          // neck joints at t = 0: the design's rest posture
  Eigen::Isometry3d X_WC0;          // its camera there, the pose the head motions start from
  bool acceleration_bound = false;  // v_prev passed to the solver (the new design)
};

constexpr int kYawBins = 6;  // 30 deg each over [-90, 90]
constexpr std::array<double, 5> kPitchEdges_deg = {-20.0, 0.0, 15.0, 30.0, 45.0};  // + down
constexpr int kPitchBins = static_cast<int>(kPitchEdges_deg.size()) - 1;
constexpr int kSpeedBins = 4;  // quarters of the case's peak angular speed
constexpr std::array<double, 4> kAccelerationEdges_rad_s2 = {0.0, 5.0, 10.0, 15.0};  // the last open
constexpr int kAccelerationBins = static_cast<int>(kAccelerationEdges_rad_s2.size());

// Why a joint stops where it does in a tick: its (margin-shrunk) limit, the velocity limit
// or the acceleration limit (|v - v_prev| <= a dt) of the tick's bounds.
enum class BoundKind { kNone, kLimit, kAcceleration, kVelocity };

// Consecutive saturated ticks of one trajectory: where the head was and how fast it moved.
struct SaturationRun {
  int trajectory = 0;
  int first_tick = 0;
  int ticks = 0;
  HeadPose first_pose, last_pose;
  double peak_speed_rad_s = 0.0;         // the target's, over the run
  double peak_acceleration_rad_s2 = 0.0;
  double max_position_error_mm = 0.0;
  double max_rotation_error_deg = 0.0;
};

struct EnvelopeStats {
  std::vector<double> ms, rotation_error_deg, position_error_mm;
  int saturated = 0;
  int jumps = 0;
  // Saturated ticks by cause (the first that applies): some joint at its limit, at its
  // acceleration bound, at its velocity bound, the budget (time or evaluations) used up,
  // anything else (a local minimum, the target out of reach within the bounds).
  int at_limit = 0, at_acceleration = 0, at_velocity = 0, out_of_budget = 0, other = 0;
  // Per joint, saturated ticks with that joint at its limit / acceleration / velocity bound.
  std::array<std::array<int, 3>, kNeckDof> joint_at{};
  std::array<std::array<int, kPitchBins>, kYawBins> ticks{}, saturated_ticks{};
  std::array<std::array<int, kPitchBins>, kYawBins> saturated_trajectories{};  // with a saturated tick there
  std::array<int, kSpeedBins> speed_ticks{}, speed_saturated{};
  std::array<int, kAccelerationBins> acceleration_ticks{}, acceleration_saturated{};
  int trajectories_saturated = 0;  // trajectories with at least one saturated tick
  // Saturated ticks by the tolerance missed: position only, rotation only, both.
  int position_only = 0, rotation_only = 0, both = 0;
  std::vector<SaturationRun> runs;
  // Conditioning: the smallest scaled singular value, and the target's head pose there.
  double sigma_min_m_per_rad = HUGE_VAL;
  HeadPose sigma_min_pose;
  Eigen::VectorXd sigma_min_q;
  // The largest position error and the target's head pose there.
  HeadPose position_max_pose;
  double saturation_pct() const { return ms.empty() ? 0.0 : 100.0 * saturated / static_cast<double>(ms.size()); }
};

int yaw_bin(double yaw_rad) {
  return std::clamp(static_cast<int>((yaw_rad + kHeadYawMax_rad) / (30.0 * kDeg)), 0, kYawBins - 1);
}

int pitch_bin(double pitch_rad) {
  for (int b = kPitchBins - 1; b > 0; --b) {
    if (pitch_rad >= kPitchEdges_deg[static_cast<std::size_t>(b)] * kDeg) return b;
  }
  return 0;
}

// The bounds IkSolver builds for a tick (IkSolver::bounds_for), and what sets each.
struct TickBounds {
  Eigen::VectorXd lb, ub;
  std::array<BoundKind, kNeckDof> lb_kind{}, ub_kind{};
};

TickBounds tick_bounds(const IkSolver& ik, const Eigen::VectorXd& q_prev, double dt_s,
                       const Eigen::VectorXd& v_prev_rad_s) {
  TickBounds b{ik.lower(), ik.upper(), {}, {}};
  b.lb_kind.fill(BoundKind::kLimit);
  b.ub_kind.fill(BoundKind::kLimit);
  for (int i = 0; i < ik.dof(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double v_max = ik.velocity_limits()[i];
    if (v_max <= 0.0) continue;
    const double center = std::clamp(q_prev[i], ik.lower()[i], ik.upper()[i]);
    double v_lo = -v_max, v_hi = v_max;
    BoundKind lo_kind = BoundKind::kVelocity, hi_kind = BoundKind::kVelocity;
    if (v_prev_rad_s.size() == ik.dof() && ik.acceleration_limits()[i] > 0.0) {
      const double v0 = std::clamp(v_prev_rad_s[i], -v_max, v_max);
      const double dv = ik.acceleration_limits()[i] * dt_s;
      if (v0 - dv > v_lo) {
        v_lo = v0 - dv;
        lo_kind = BoundKind::kAcceleration;
      }
      if (v0 + dv < v_hi) {
        v_hi = v0 + dv;
        hi_kind = BoundKind::kAcceleration;
      }
    }
    b.lb[i] = std::clamp(center + v_lo * dt_s, ik.lower()[i], ik.upper()[i]);
    b.ub[i] = std::clamp(center + v_hi * dt_s, ik.lower()[i], ik.upper()[i]);
    if (b.lb[i] > ik.lower()[i]) b.lb_kind[u] = lo_kind;
    if (b.ub[i] < ik.upper()[i]) b.ub_kind[u] = hi_kind;
  }
  return b;
}

void classify_saturation(const IkSolver& ik, const IkResult& r, const TickBounds& b, EnvelopeStats& s) {
  std::array<bool, 4> any{};
  for (int i = 0; i < ik.dof(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    BoundKind kind = BoundKind::kNone;
    if (r.q[i] <= b.lb[i] + kAtBound_rad) kind = b.lb_kind[u];
    if (r.q[i] >= b.ub[i] - kAtBound_rad) kind = b.ub_kind[u];
    if (kind == BoundKind::kNone) continue;
    any[static_cast<std::size_t>(kind)] = true;
    ++s.joint_at[u][static_cast<std::size_t>(kind) - 1];
  }
  if (any[static_cast<std::size_t>(BoundKind::kLimit)]) {
    ++s.at_limit;
  } else if (any[static_cast<std::size_t>(BoundKind::kAcceleration)]) {
    ++s.at_acceleration;
  } else if (any[static_cast<std::size_t>(BoundKind::kVelocity)]) {
    ++s.at_velocity;
  } else if (r.solve_time_s >= ik.options().time_budget_s || r.evaluations >= ik.options().max_evaluations) {
    ++s.out_of_budget;
  } else {
    ++s.other;
  }
}

double sigma_min_m_per_rad(const KinematicChain& chain, const Eigen::VectorXd& q) {
  Eigen::Isometry3d X;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, chain.dof());
  chain.forward_kinematics_and_jacobian(q, X, J);
  J.topRows<3>() *= kRotationLength_m;
  return Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff();
}

// The service's head loop over every trajectory: q_prev and the seed are the last command,
// v_prev the velocity of the last two commands, the joint-jump guard as in ik_svc.
EnvelopeStats run_design(const HeadDesign& d, const std::vector<std::vector<HeadPose>>& trajectories,
                         const Eigen::VectorXd& q_torso, double peak_speed_rad_s) {
  const double dt_s = 1.0 / kRate_hz;
  const JointJumpGuard jump_guard(kJointJump_rad);
  const IkSolver& ik = d.solver->solver();
  EnvelopeStats s;
  double position_max_mm = -1.0;
  for (std::size_t t = 0; t < trajectories.size(); ++t) {
    const std::vector<HeadPose>& ticks = trajectories[t];
    std::optional<SaturationRun> run;
    Eigen::VectorXd q_cmd = d.q_start;
    Eigen::VectorXd v_cmd = Eigen::VectorXd::Zero(kNeckDof);
    Eigen::Vector3d w_prev = Eigen::Vector3d::Zero();  // the target's angular velocity (rad/s, in C)
    const int saturated_before = s.saturated;
    std::array<std::array<bool, kPitchBins>, kYawBins> saturated_here{};
    for (std::size_t k = 1; k < ticks.size(); ++k) {
      const Eigen::Isometry3d X_WC_target = d.X_WC0 * X_C0C(ticks[k]);
      const Eigen::VectorXd q_prev = q_cmd;
      const Eigen::VectorXd v_prev = d.acceleration_bound ? v_cmd : Eigen::VectorXd();
      const auto t0 = Clock::now();
      const IkResult r = d.solver->solve(X_WC_target, q_torso, q_prev, q_prev, dt_s, v_prev);
      s.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      if (!jump_guard.accept(r.q, q_prev)) {
        ++s.jumps;
        v_cmd.setZero();
      } else {
        v_cmd = (r.q - q_prev) / dt_s;
        q_cmd = r.q;
      }
      const Eigen::Isometry3d X_WC = d.scene->X_WC(q_torso, r.q);
      s.rotation_error_deg.push_back(angle_between_rad(X_WC.linear(), X_WC_target.linear()) / kDeg);
      s.position_error_mm.push_back(1e3 * (X_WC.translation() - X_WC_target.translation()).norm());
      if (s.position_error_mm.back() > position_max_mm) {
        position_max_mm = s.position_error_mm.back();
        s.position_max_pose = ticks[k];
      }
      const double sigma = sigma_min_m_per_rad(d.scene->neck_chain(), r.q);
      if (sigma < s.sigma_min_m_per_rad) {
        s.sigma_min_m_per_rad = sigma;
        s.sigma_min_pose = ticks[k];
        s.sigma_min_q = r.q;
      }
      const auto yb = static_cast<std::size_t>(yaw_bin(ticks[k].angles.yaw_rad));
      const auto pb = static_cast<std::size_t>(pitch_bin(ticks[k].angles.pitch_rad));
      const Eigen::Vector3d w = math::log_so3(math::head_rotation(ticks[k - 1].angles).transpose() *
                                              math::head_rotation(ticks[k].angles)) * kRate_hz;
      const double acceleration_rad_s2 = (w - w_prev).norm() * kRate_hz;
      w_prev = w;
      const auto sb = static_cast<std::size_t>(
          std::clamp(static_cast<int>(kSpeedBins * w.norm() / peak_speed_rad_s), 0, kSpeedBins - 1));
      std::size_t ab = 0;
      while (ab + 1 < kAccelerationBins && acceleration_rad_s2 >= kAccelerationEdges_rad_s2[ab + 1]) ++ab;
      ++s.ticks[yb][pb];
      ++s.speed_ticks[sb];
      ++s.acceleration_ticks[ab];
      if (r.saturated) {
        ++s.saturated;
        ++s.saturated_ticks[yb][pb];
        saturated_here[yb][pb] = true;
        ++s.speed_saturated[sb];
        ++s.acceleration_saturated[ab];
        classify_saturation(ik, r, tick_bounds(ik, q_prev, dt_s, v_prev), s);
        const bool position_missed = r.position_error_m[0] > ik.options().tolerance_position_m;
        const bool rotation_missed = r.rotation_error_rad[0] > ik.options().tolerance_rotation_rad;
        s.position_only += position_missed && !rotation_missed ? 1 : 0;
        s.rotation_only += rotation_missed && !position_missed ? 1 : 0;
        s.both += position_missed && rotation_missed ? 1 : 0;
        if (!run) run = SaturationRun{static_cast<int>(t), static_cast<int>(k), 0, ticks[k], ticks[k], 0, 0, 0, 0};
        ++run->ticks;
        run->last_pose = ticks[k];
        run->peak_speed_rad_s = std::max(run->peak_speed_rad_s, w.norm());
        run->peak_acceleration_rad_s2 = std::max(run->peak_acceleration_rad_s2, acceleration_rad_s2);
        run->max_position_error_mm = std::max(run->max_position_error_mm, s.position_error_mm.back());
        run->max_rotation_error_deg = std::max(run->max_rotation_error_deg, s.rotation_error_deg.back());
      } else if (run) {
        s.runs.push_back(*run);
        run.reset();
      }
    }
    if (run) s.runs.push_back(*run);
    for (std::size_t y = 0; y < kYawBins; ++y) {
      for (std::size_t p = 0; p < kPitchBins; ++p) s.saturated_trajectories[y][p] += saturated_here[y][p] ? 1 : 0;
    }
    if (s.saturated > saturated_before) ++s.trajectories_saturated;
  }
  return s;
}

std::string describe(const HeadPose& h) {
  char text[200];
  std::snprintf(text, sizeof(text), "yaw %.0f, pitch %.0f (+ down), roll %.0f deg, pivot shift [%.0f %.0f %.0f] mm",
                h.angles.yaw_rad / kDeg, h.angles.pitch_rad / kDeg, h.angles.roll_rad / kDeg, 1e3 * h.dp_C0P.x(),
                1e3 * h.dp_C0P.y(), 1e3 * h.dp_C0P.z());
  return text;
}

// Where and why a design saturates, and where it is worst conditioned (stdout, beside the
// table; not in the JSON).
void print_diagnostics(const std::string& case_name, const HeadDesign& d, const EnvelopeStats& s) {
  std::printf("\n%s, %s: %d of %zu ticks saturated (%.2f %%), in %d trajectories: joint limit %d,"
              " acceleration bound %d, velocity bound %d, budget %d, other %d; joint jumps %d\n",
              case_name.c_str(), d.name.c_str(), s.saturated, s.ms.size(), s.saturation_pct(),
              s.trajectories_saturated, s.at_limit, s.at_acceleration, s.at_velocity, s.out_of_budget, s.other,
              s.jumps);
  const std::vector<std::string>& names = d.scene->joint_names("neck");
  std::printf("  saturated ticks with the joint at its limit / acceleration / velocity bound:");
  for (std::size_t i = 0; i < kNeckDof; ++i) {
    std::printf(" %s %d/%d/%d", names[i].c_str(), s.joint_at[i][0], s.joint_at[i][1], s.joint_at[i][2]);
  }
  std::printf("\n  saturated %% of ticks by target angular speed (quarters of the peak):");
  for (std::size_t b = 0; b < kSpeedBins; ++b) {
    std::printf(" %.1f%% of %d", s.speed_ticks[b] == 0 ? 0.0 : 100.0 * s.speed_saturated[b] / s.speed_ticks[b],
                s.speed_ticks[b]);
  }
  std::printf("\n  saturated %% of ticks by target angular acceleration (rad/s^2):");
  for (std::size_t b = 0; b < kAccelerationBins; ++b) {
    std::printf(" [%.0f,%s) %.1f%% of %d", kAccelerationEdges_rad_s2[b],
                b + 1 < kAccelerationBins ? std::to_string(static_cast<int>(kAccelerationEdges_rad_s2[b + 1])).c_str() : "",
                s.acceleration_ticks[b] == 0 ? 0.0 : 100.0 * s.acceleration_saturated[b] / s.acceleration_ticks[b],
                s.acceleration_ticks[b]);
  }
  std::printf("\n  saturated ticks missing the position tolerance only %d, the rotation tolerance only %d, both %d\n",
              s.position_only, s.rotation_only, s.both);
  std::vector<SaturationRun> runs = s.runs;
  std::sort(runs.begin(), runs.end(), [](const SaturationRun& a, const SaturationRun& b) { return a.ticks > b.ticks; });
  for (std::size_t i = 0; i < std::min<std::size_t>(runs.size(), 5); ++i) {
    const SaturationRun& run = runs[i];
    std::printf("  run of %d ticks, trajectory %d from tick %d: from %s to %s; target up to %.2f rad/s, %.1f rad/s^2;"
                " errors up to %.1f mm, %.2f deg\n",
                run.ticks, run.trajectory, run.first_tick, describe(run.first_pose).c_str(),
                describe(run.last_pose).c_str(), run.peak_speed_rad_s, run.peak_acceleration_rad_s2,
                run.max_position_error_mm, run.max_rotation_error_deg);
  }
  std::printf("  largest position error at %s\n", describe(s.position_max_pose).c_str());
  std::printf("  smallest scaled sigma %.4f m/rad at %s, q [%.2f %.2f %.2f %.2f %.2f %.2f] rad\n",
              s.sigma_min_m_per_rad, describe(s.sigma_min_pose).c_str(), s.sigma_min_q[0], s.sigma_min_q[1],
              s.sigma_min_q[2], s.sigma_min_q[3], s.sigma_min_q[4], s.sigma_min_q[5]);
  std::printf("  saturated %% of ticks by target yaw (deg, + left) and pitch (deg, + down), (trajectories):\n  %-12s",
              "pitch\\yaw");
  for (int y = 0; y < kYawBins; ++y) std::printf("          [%4d,%4d)", -90 + 30 * y, -60 + 30 * y);
  std::printf("\n");
  for (std::size_t p = 0; p < kPitchBins; ++p) {
    std::printf("  [%3.0f,%3.0f)   ", kPitchEdges_deg[p], kPitchEdges_deg[p + 1]);
    for (std::size_t y = 0; y < kYawBins; ++y) {
      if (s.ticks[y][p] == 0) {
        std::printf(" %20s", "-");
      } else {
        std::printf(" %5.1f%% of %5d (%2d)", 100.0 * s.saturated_ticks[y][p] / s.ticks[y][p], s.ticks[y][p],
                    s.saturated_trajectories[y][p]);
      }
    }
    std::printf("\n");
  }
}

// Rows of one case, the new design with the old as baseline (ratio = old / new, so higher
// means the new design does better; for the conditioning new / old, higher is better too).
void add_case_rows(bench::BenchReport& report, const std::string& case_name, const EnvelopeStats& now,
                   const EnvelopeStats& old, const std::string& old_name, double peak_speed_rad_s,
                   double peak_pivot_speed_m_s) {
  auto against = [&](const std::string& metric, double value, double baseline, const std::string& unit) {
    bench::BenchRow row = bench::BenchRow::measured(case_name, metric, value, unit).against(old_name, baseline);
    if (value <= 0.0) row.ratio.reset();  // nothing to divide by: see the values
    return row;
  };
  const double sat = now.saturation_pct();
  report.add(against("saturation", sat, old.saturation_pct(), "%")
                 .with_target("<= 2 %", sat <= kSaturationMax_pct));
  const double rot95 = bench::percentile(now.rotation_error_deg, 0.95);
  report.add(against("rotation p95", rot95, bench::percentile(old.rotation_error_deg, 0.95), "deg")
                 .with_target("<= 2 deg", rot95 <= kRotationP95Max_deg));
  const double pos95 = bench::percentile(now.position_error_mm, 0.95);
  report.add(against("position p95", pos95, bench::percentile(old.position_error_mm, 0.95), "mm")
                 .with_target("<= 10 mm", pos95 <= kPositionP95Max_mm));
  report.add(against("rotation max", bench::percentile(now.rotation_error_deg, 1.0),
                     bench::percentile(old.rotation_error_deg, 1.0), "deg"));
  report.add(against("position max", bench::percentile(now.position_error_mm, 1.0),
                     bench::percentile(old.position_error_mm, 1.0), "mm"));
  report.add(against("median", bench::percentile(now.ms, 0.5), bench::percentile(old.ms, 0.5), "ms"));
  report.add(against("p99", bench::percentile(now.ms, 0.99), bench::percentile(old.ms, 0.99), "ms"));
  bench::BenchRow sigma = against("min sigma J", now.sigma_min_m_per_rad, old.sigma_min_m_per_rad, "m/rad");
  sigma.ratio = now.sigma_min_m_per_rad / std::max(old.sigma_min_m_per_rad, 1e-12);
  report.add(sigma);
  report.add(bench::BenchRow::measured(case_name, "peak target speed", peak_speed_rad_s, "rad/s"));
  report.add(bench::BenchRow::measured(case_name, "peak pivot speed", peak_pivot_speed_m_s, "m/s"));
  report.add(bench::BenchRow::measured(case_name, "samples", static_cast<double>(now.ms.size()), "ticks"));
}

}  // namespace

void add_head_envelope_rows(bench::BenchReport& report, bool quick) {
  const int trajectories = quick ? 3 : 80;
  const std::filesystem::path scene_path = RobotScene::default_scene_path();
  const RobotScene scene = RobotScene::load(scene_path);
  const Eigen::VectorXd q_torso = scene.body_nominal().head<kTorsoDof>();

  // The new design, configured as ik_svc's head thread.
  HeadSolver new_solver(scene, service_head_options(), HeadSolver::kDefaultWPosition, HeadSolver::kDefaultWRotation);
  const NeckRateLimits limits =
      shipped_neck_rate_limits(scene, std::filesystem::path(EGOMI_SOURCE_DIR) / "deploy/config/neck_driver.yaml");
  new_solver.solver().set_rate_limits(limits.velocity_rad_s, limits.acceleration_rad_s2);
  const HeadDesign new_design{"new head design", &scene, &new_solver, scene.neck_nominal(),
                              scene.X_WC(q_torso, scene.neck_nominal()), true};

  // The old design: the shipped scene with the old camera mount and mid-limit rest, written
  // beside copies of the URDFs; the URDF's velocity limits, no acceleration limit. It cannot
  // reach the new design's forward-looking nominal camera pose (printed below), so its head
  // motions start from its own camera at its rest: the same motions, relative to each
  // design's nominal camera pose.
  const Eigen::VectorXd q_mid = 0.5 * (scene.neck_lower() + scene.neck_upper());
  const testing::TempDir dir("egomi-ik-bench-old-head");
  for (const char* urdf : {"egomi_rby1_torso_arms.urdf", "egomi_yam_neck.urdf"}) {
    std::filesystem::copy_file(scene_path.parent_path() / urdf, dir.file(urdf));
  }
  std::ofstream(dir.file("old_head_scene.yaml")) << old_design_scene_text(read_text(scene_path), q_mid);
  const RobotScene old_scene = RobotScene::load(dir.file("old_head_scene.yaml"));
  HeadSolver old_solver(old_scene, service_head_options(), kOldWPosition, kOldWRotation);
  old_solver.solver().set_rest(q_mid);
  const HeadDesign old_design{"old head design", &old_scene, &old_solver, q_mid, old_scene.X_WC(q_torso, q_mid),
                              false};

  const auto [old_reach_rad, old_reach_m] = old_design_reach_of(old_scene, new_design.X_WC0, q_torso);
  const Eigen::Vector3d x_new = new_design.X_WC0.linear().col(0), x_old = old_design.X_WC0.linear().col(0);
  std::printf("\nhead envelope: nominal camera (optical axis x_C in W): new design at [%.3f %.3f %.3f] m looking"
              " [%.2f %.2f %.2f], old design at [%.3f %.3f %.3f] m looking [%.2f %.2f %.2f]; the old design's"
              " closest approach to the new nominal pose: %.1f deg, %.1f mm. Scaled Jacobian sigma_min at rest:"
              " new %.4f, old %.4f m/rad\n",
              new_design.X_WC0.translation().x(), new_design.X_WC0.translation().y(),
              new_design.X_WC0.translation().z(), x_new.x(), x_new.y(), x_new.z(),
              old_design.X_WC0.translation().x(), old_design.X_WC0.translation().y(),
              old_design.X_WC0.translation().z(), x_old.x(), x_old.y(), x_old.z(), old_reach_rad / kDeg,
              1e3 * old_reach_m, sigma_min_m_per_rad(scene.neck_chain(), scene.neck_nominal()),
              sigma_min_m_per_rad(old_scene.neck_chain(), q_mid));

  const std::array<double, 2> speeds_rad_s = {1.0, 2.0};
  for (std::size_t c = 0; c < speeds_rad_s.size(); ++c) {
    const std::string case_name = "head envelope " + std::to_string(static_cast<int>(speeds_rad_s[c])) + " rad/s";
    const auto ticks = make_head_trajectories(trajectories, speeds_rad_s[c], 15 + static_cast<uint32_t>(c));
    const EnvelopeStats now = run_design(new_design, ticks, q_torso, speeds_rad_s[c]);
    const EnvelopeStats old = run_design(old_design, ticks, q_torso, speeds_rad_s[c]);
    print_diagnostics(case_name, new_design, now);
    print_diagnostics(case_name, old_design, old);
    add_case_rows(report, case_name, now, old, old_design.name, peak_angular_speed_rad_s(ticks),
                  peak_pivot_speed_m_s(ticks));
  }
}

}  // namespace egomi::ik
