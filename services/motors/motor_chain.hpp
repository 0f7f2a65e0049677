// The runtime of one CAN bus of DM motors (one joint group): a control thread that, at the
// configured rate, sends every motor its MIT command and collects the replies, with the
// safety behaviour of docs/motor_drivers.md:
//
//   start-up    registers PMAX/VMAX/TMAX read from every motor and used for scaling,
//               CTRL_MODE checked and set to MIT, the motor's TIMEOUT register written;
//               retried until every motor has answered; only then enable (CONFIGURED ->
//               INACTIVE). Without a home the chain is ACTIVE at once and damps until the
//               first command.
//   homing      with a home_rad on every joint the chain stays INACTIVE after enable: it
//               damps while it checks (in two consecutive replies) that every joint is inside
//               its limits [min_rad, max_rad], refuses to move (ERROR, damping) if one is not,
//               else follows a straight line in joint space to home (HomingProfile, one step
//               per cycle) with the configured gains. Once the line is done and every joint is
//               within home_tolerance_rad of home it is ACTIVE and holds home until the first
//               command. Commands meanwhile are ignored and counted (command_while_homing);
//               an e-stop damps, and its release restarts homing from where the joints are.
//   tracking    25 Hz targets interpolated to the loop rate within velocity and acceleration
//               limits, clipped to the joint limits; gains per joint from the config unless
//               the command carries its own.
//   damping     kp = 0, kd > 0: before the first command (without a home), when commands
//               stop for longer than command_timeout_s (a health fault, cleared by the next
//               command), while the e-stop is engaged, and in the error state.
//   error       any motor fault code (or a motor that disabled itself), a motor silent for
//               motor_lost_s, a measured position beyond the limits by more than
//               limit_margin_rad (each seen in two consecutive cycles), bus-off, a joint
//               outside its limits when homing would start: every motor damped, latched
//               (fail-fast) until request_reset(); after a reset the chain homes again (if it
//               has a home) and moves only on a command newer than the reset.
//   stop        damping for stop_damping_s, then every motor disabled.
//
// Threading: start() spawns the control thread; set_targets(), set_estop(), request_reset(),
// snapshot() and stop() may be called from any thread. The state callback runs on the control
// thread once per cycle and must return quickly (publish and go). Nothing in the loop throws:
// bus failures and bad frames are counted by reason in the ErrorCounters given.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "services/can/can_bus.hpp"
#include "services/core/error_counters.hpp"
#include "services/core/loop_monitor.hpp"
#include "services/motors/chain_config.hpp"
#include "services/motors/chain_counters.hpp"
#include "services/motors/chain_homing.hpp"
#include "services/motors/joint_interpolator.hpp"

namespace egomi::motors {

enum class ChainLifecycle { kConfigured, kInactive, kActive, kError, kFinalized };
const char* lifecycle_name(ChainLifecycle lifecycle);

// What one motor last said, in the joint frame (direction and offset applied).
struct MotorReading {
  bool answered = false;           // replied since the last (re)configuration
  int64_t last_reply_mono_ns = 0;
  int64_t last_reply_stamp_ns = 0;  // CLOCK_REALTIME receive stamp of that reply
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double torque_Nm = 0.0;
  double temp_mosfet_C = 0.0;
  double temp_rotor_C = 0.0;
  uint8_t state = 0;                // DM state code (dm::MotorState)
  uint64_t lost_replies = 0;
  can::dm::MotorLimits limits;      // as read from the motor's registers
};

struct ChainSnapshot {
  ChainLifecycle lifecycle = ChainLifecycle::kConfigured;
  std::string message;              // the fault, or what the chain waits for; empty when fine
  bool estop = false;
  bool damping = true;              // the commands of this cycle were damping
  bool command_timed_out = false;
  bool homed = true;                // no home configured, or home reached since the last enable
  bool homing = false;              // enabled and on the way home (lifecycle INACTIVE)
  double home_remaining_rad = 0.0;  // while homing: the largest |measured - home| of the joints
  uint64_t cycle = 0;
  int64_t stamp_ns = 0;             // newest reply of this cycle (CLOCK_REALTIME)
  std::size_t count = 0;
  std::array<MotorReading, kMaxMotorsPerChain> motors{};
  std::array<Setpoint, kMaxMotorsPerChain> setpoints{};  // joint frame, what was commanded
};

// One target per joint of the chain, joint frame. Gains apply only when use_gains.
struct JointTargets {
  std::size_t count = 0;
  std::array<double, kMaxMotorsPerChain> position_rad{};
  std::array<double, kMaxMotorsPerChain> effort_Nm{};
  bool use_gains = false;
  std::array<double, kMaxMotorsPerChain> kp_Nm_per_rad{};
  std::array<double, kMaxMotorsPerChain> kd_Nm_s_per_rad{};
};

enum class TargetResult {
  kAccepted,
  kWrongCount,
  kNotFinite,
  kGainsOutOfRange,
  kIgnoredWhileHoming,
};

class MotorChain {
 public:
  using StateCallback = std::function<void(const ChainSnapshot&)>;

  // `errors` and `loop` must outlive the chain. The bus is owned and used only by the
  // control thread.
  MotorChain(ChainConfig config, std::unique_ptr<can::CanBus> bus, ErrorCounters& errors,
             LoopMonitor& loop, StateCallback on_state);
  ~MotorChain();
  MotorChain(const MotorChain&) = delete;
  MotorChain& operator=(const MotorChain&) = delete;

  void start();
  // Damps for stop_damping_s, disables every motor, joins the thread. Idempotent.
  void stop();

  // Rejected targets are counted by reason and leave the previous target in place; so are
  // valid targets that arrive while the chain homes (kIgnoredWhileHoming).
  TargetResult set_targets(const JointTargets& targets);
  void set_estop(bool engaged);
  void request_reset();

  ChainSnapshot snapshot() const;
  const ChainConfig& config() const { return config_; }
  // The control thread's CPU-time clock (pthread_getcpuclockid), for benchmarks. Valid after
  // start() and before stop().
  clockid_t control_thread_cpu_clock() const;

 private:
  struct PendingTargets {
    JointTargets targets;
    int64_t received_mono_ns = 0;
    uint64_t seq = 0;
  };

  void run();
  bool configure_motors();
  bool configure_motor(std::size_t i);
  bool register_transfer(std::size_t i, can::dm::RegisterOp op, can::dm::Register rid,
                         uint32_t raw, uint32_t* reply_raw);
  bool special_all(can::dm::Special special);
  void cycle(int64_t now_mono_ns);
  void build_commands(int64_t now_mono_ns, bool* damping);
  void exchange(int64_t now_mono_ns);
  void handle_frame(const can::CanFrame& frame, int64_t now_mono_ns);
  void check_safety(int64_t now_mono_ns);
  void enable_done();
  ChainHoming::Readings homing_readings() const;
  void advance_homing();
  void finish_homing();
  void enter_error(const std::string& why);
  void publish();
  void shutdown_motors();
  bool sleep_until(int64_t deadline_mono_ns);
  int index_of_master(uint32_t id) const;

  const ChainConfig config_;
  const std::unique_ptr<can::CanBus> bus_;
  LoopMonitor& loop_;
  const StateCallback on_state_;
  ChainCounters counters_;
  const double period_s_;

  // Shared with other threads.
  mutable std::mutex mutex_;
  PendingTargets pending_;
  ChainSnapshot published_;
  std::atomic<bool> estop_{false};
  std::atomic<bool> reset_requested_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> homing_{false};  // commands are ignored and counted
  std::thread thread_;

  // Control thread only.
  ChainSnapshot state_;
  std::array<JointInterpolator, kMaxMotorsPerChain> interpolators_;
  std::array<can::dm::MitCommand, kMaxMotorsPerChain> commands_{};
  std::array<int64_t, kMaxMotorsPerChain> sent_mono_ns_{};
  std::array<bool, kMaxMotorsPerChain> replied_{};
  std::array<int, kMaxMotorsPerChain> suspect_cycles_{};
  std::array<int8_t, can::kStandardIdMask + 1> index_by_master_id_{};
  JointTargets active_targets_;
  uint64_t applied_seq_ = 0;
  int64_t armed_after_mono_ns_ = 0;   // commands received before this are ignored
  int64_t last_command_mono_ns_ = 0;
  int64_t last_target_mono_ns_ = 0;
  bool tracking_ = false;
  bool estop_seen_ = false;
  ChainHoming homing_plan_;      // inactive unless the chain has a home
  bool holding_home_ = false;    // homed, no command yet: home held with the configured gains
};

}  // namespace egomi::motors
