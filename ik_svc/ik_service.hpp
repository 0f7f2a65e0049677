// IkService: the ik_svc process. Two solver instances run in parallel every tick, as two
// threads of this one process (docs/ik_svc.md says why): the body thread (torso + arms,
// BodySolver) publishes joints/{torso,arm_left,arm_right}/command, the head thread (neck,
// HeadSolver) publishes joints/neck/command. The run() thread is the FK publisher: from
// joints/*/state and gripper/*/state it publishes state/ee, stamped with the oldest
// measurement it used.
//
// Latency compensation: each solver solves for the target extrapolated with the twist it
// carries (target/ee twist_W) to now + the solver's lead_s, so that the measured pose matches
// the target at the same time instead of trailing it by the pipeline's delay.
//
// Before the first accepted target and the first measured joints of its groups a solver
// thread publishes nothing. A rejected target (TargetGuard) or a rejected solution (joint
// jump) is counted on health and the last command is held (re-published each tick).
//
// Threading: configure() and run() from the main thread (service_main); the solver threads
// are started and joined inside run().
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "ik_svc/ik_solver.hpp"
#include "ik_svc/measured_state.hpp"
#include "ik_svc/robot_scene.hpp"
#include "ik_svc/target_guard.hpp"
#include "services/dds/service_main.hpp"
#include "services/math/ee_twist.hpp"
#include "services/math/ee_vector.hpp"

namespace egomi::ik {

class IkService final : public dds::Service {
 public:
  // Default leads: the delay from a joint command to the measured joints reaching it (the
  // driver's interpolation over one command period, the motors' tracking, the feedback),
  // measured in ./egomi demo (docs/ik_svc.md "Latency compensation").
  static constexpr double kDefaultBodyLead_s = 0.03;
  static constexpr double kDefaultHeadLead_s = 0.04;

  void configure(const config::Section& section) override;
  int run(dds::Node& node, ShutdownSignal& shutdown) override;

 private:
  struct Target {
    math::EeSample sample;
    math::EeTwist twist;
    int64_t stamp_ns = 0;
    uint64_t seq = 0;  // counts accepted targets
  };
  struct SolverConfig {
    IkOptions options;
    double w_position = 50.0;
    double w_rotation = 10.0;
    double lead_s = 0.0;  // solve for the target this far past now (the pipeline's delay)
  };

  void body_loop(dds::Node& node, ShutdownSignal& shutdown);
  void head_loop(dds::Node& node, ShutdownSignal& shutdown);
  void fk_loop(dds::Node& node, ShutdownSignal& shutdown);
  std::optional<Target> latest_target() const;
  static SolverConfig read_solver(const config::Section& s, const SolverConfig& defaults);
  // The target extrapolated to now + lead_s (realtime clock), at most max_extrapolation_s_
  // past its stamp.
  math::EeSample predicted(const Target& target, double lead_s) const;
  // Velocity and acceleration limits of the neck from the neck driver's chain config.
  void read_neck_rate_limits(const config::Section& head);

  std::optional<RobotScene> scene_;
  std::optional<TargetGuard> guard_;
  math::Rot6dLayout layout_ = math::kDefaultRot6dLayout;
  double rate_hz_ = 50.0;
  double joint_jump_rad_ = 0.5;
  double target_timeout_s_ = 0.15;
  double max_extrapolation_s_ = 0.2;
  double max_twist_rad_s_ = 10.0;
  double max_twist_m_s_ = 3.0;
  Eigen::VectorXd neck_velocity_rad_s_, neck_acceleration_rad_s2_;  // empty: the URDF's, none
  bool warm_start_measured_ = false;
  bool head_torso_measured_ = false;
  SolverConfig body_, head_;

  // Latest residuals and solve times for the health message (written by the solver threads).
  struct Residuals {
    std::atomic<double> body_left_mm{0.0}, body_right_mm{0.0}, head_mm{0.0};
    std::atomic<double> body_ms{0.0}, head_ms{0.0};
  };

  MeasuredState measured_;
  Residuals residuals_;
  mutable std::mutex target_mutex_;
  Target target_;
  int64_t target_received_mono_ns_ = 0;
  std::mutex torso_mutex_;
  Eigen::VectorXd torso_solution_;  // the body thread's latest torso command (empty before)
};

}  // namespace egomi::ik
