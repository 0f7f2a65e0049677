// The 2F-85 driver logic over one RtuMaster: connection with backoff, the activation
// sequence of the manual, optional calibration, and the cycle that writes commands and
// polls status. It does one bus transaction per step(), started every 1 / poll_rate_hz, and
// never starts a request less than min_request_interval_s after the previous exchange
// completed (the device's minimum spacing, at most 200 Hz).
//
// Lifecycle (ros2_control): UNCONFIGURED before the device first opens; CONFIGURED once the
// port is open; INACTIVE while activating, or when the gripper is found not activated and
// waits for an explicit reactivation; ACTIVE while commands are applied; ERROR on a major
// gripper fault (held until request_reactivation(), never automatic: re-activation sweeps
// the fingers and drops the object), on a lost device (reopened with backoff, ACTIVE again
// once the gripper answers and is still activated), on activation timeout, or while the
// gripper does not answer.
//
// The cycle: a command that differs from the last one written goes out with its status
// read in one FC23 exchange; otherwise the status is polled with FC04. With no command the
// gripper holds the last one (after activation: nothing is commanded, the fingers stay).
// Bus errors (timeouts, bad CRC, wrong slave, ...) are counted by reason in `errors`.
//
// E-stop (set_estop): the fingers are stopped where they are (rGTO = 0, written as soon as the
// device allows: min_request_interval_s after the previous exchange ended, not at the next poll),
// commands are dropped while it is engaged, and after its release nothing moves until a new
// command arrives. A Robotiq gripper has no damping mode; stopping keeps a grasped object.
//
// Threading: step(), reading() and next_due_mono_ns() from the loop thread only;
// set_command(), set_estop() and request_reactivation() from any thread.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "egomi_msgs/Common.h"
#include "gripper_driver/calibration.hpp"
#include "gripper_driver/robotiq_registers.hpp"
#include "gripper_driver/rtu_master.hpp"
#include "services/core/error_counters.hpp"

namespace egomi::gripper {

struct DriverOptions {
  SerialOptions serial;
  double poll_rate_hz = 125.0;
  double min_request_interval_s = 0.005;
  double activation_timeout_s = 5.0;
  double no_response_fault_s = 0.25;   // no valid reply for this long: ERROR "no_response"
  bool activate_on_start = true;
  bool measure_calibration = false;    // else `calibration` as configured
  Calibration calibration;
  double reconnect_min_s = 0.05;
  double reconnect_max_s = 2.0;
};

// A normalised command (each 0..1, already validated: no NaN).
struct DriverCommand {
  float closure = 0.0F;
  float speed = 1.0F;
  float force = 0.5F;
};

struct GripperReading {
  egomi::msg::LifecycleState state = egomi::msg::LIFECYCLE_UNCONFIGURED;
  bool have_status = false;
  StatusRegisters status;
  int64_t stamp_ns = 0;       // CLOCK_REALTIME when the status was read
  float closure = 0.0F;
  float current_A = 0.0F;
  std::string fault_name;     // decoded gFLT, or the driver's own fault ("device_lost", ...)
  Calibration calibration;
  uint64_t transactions = 0;
  uint64_t status_reads = 0;
  int64_t min_request_gap_ns = 0;  // shortest start-to-start gap between two requests so far
  int64_t last_request_start_ns = 0;  // CLOCK_MONOTONIC: when the last request was begun
  int64_t last_request_end_ns = 0;    // and when its exchange completed (reply, error, timeout)
};

class GripperDriver {
 public:
  GripperDriver(DriverOptions options, ErrorCounters& errors);

  // False (the command dropped) while the e-stop is engaged.
  bool set_command(const DriverCommand& command);
  void set_estop(bool engaged);
  void request_reactivation();

  // Performs at most one bus transaction (or one reopen attempt) if it is due; returns
  // true when reading() changed. Never blocks longer than one response timeout.
  bool step();
  int64_t next_due_mono_ns() const { return next_due_ns_; }
  const GripperReading& reading() const { return reading_; }

 private:
  enum class Phase { kClosed, kProbe, kReset, kActivate, kWaitActivated, kCalibrateOpen,
                     kCalibrateClose, kRunning, kIdle, kFaulted };

  bool try_open();
  bool transact(Phase phase);
  bool poll_status(int count);
  // One FC23 exchange: the command registers written, the status read back. Returns true
  // like poll_status: a failed exchange is handled by on_bus_outcome and the loop goes on.
  bool write_command(const CommandRegisters& command);
  bool on_bus_outcome(BusOutcome outcome);
  void accept_status(const uint16_t* regs, int count);
  void enter(Phase phase, egomi::msg::LifecycleState state, std::string fault = "");
  void start_activation();

  DriverOptions options_;
  ErrorCounters& errors_;
  RtuMaster master_;
  GripperReading reading_;
  Phase phase_ = Phase::kClosed;
  int64_t next_due_ns_ = 0;
  int64_t last_reply_ns_ = 0;
  int64_t phase_start_ns_ = 0;
  double backoff_s_ = 0.0;
  bool opened_once_ = false;
  bool activated_once_ = false;
  egomi::msg::LifecycleState nominal_state_ = egomi::msg::LIFECYCLE_UNCONFIGURED;
  std::string driver_fault_;
  std::optional<CommandRegisters> written_;
  uint8_t measured_open_raw_ = 0;

  std::mutex mutex_;  // guards the mailbox below
  std::optional<DriverCommand> pending_;
  bool reactivate_ = false;
  bool estop_ = false;
};

}  // namespace egomi::gripper
