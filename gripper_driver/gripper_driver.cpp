// The 2F-85 driver cycle (see gripper_driver.hpp).
#include "gripper_driver/gripper_driver.hpp"

#include <algorithm>
#include <utility>

#include "services/core/clock.hpp"

namespace egomi::gripper {
namespace {

using egomi::msg::LifecycleState;
constexpr uint8_t kActivatedByte0 = 0x31;  // gACT = 1, gSTA = 3

}  // namespace

GripperDriver::GripperDriver(DriverOptions options, ErrorCounters& errors)
    : options_(std::move(options)), errors_(errors) {
  reading_.calibration = options_.calibration;
  backoff_s_ = options_.reconnect_min_s;
}

bool GripperDriver::set_command(const DriverCommand& command) {
  const std::lock_guard lock(mutex_);
  if (estop_) return false;
  pending_ = command;
  return true;
}

void GripperDriver::set_estop(bool engaged) {
  const std::lock_guard lock(mutex_);
  estop_ = engaged;
  if (engaged) pending_.reset();
}

void GripperDriver::request_reactivation() {
  const std::lock_guard lock(mutex_);
  reactivate_ = true;
}

void GripperDriver::enter(Phase phase, LifecycleState state, std::string fault) {
  phase_ = phase;
  phase_start_ns_ = monotonic_ns();
  reading_.state = state;
  nominal_state_ = state;
  driver_fault_ = std::move(fault);
  reading_.fault_name = driver_fault_.empty() && reading_.have_status
                            ? std::string(fault_name(reading_.status.gFLT))
                            : driver_fault_;
}

void GripperDriver::start_activation() {
  {
    const std::lock_guard lock(mutex_);
    reactivate_ = false;
    pending_.reset();  // a command from before the re-activation is not replayed
  }
  written_.reset();
  enter(Phase::kReset, msg::LIFECYCLE_INACTIVE);
}

bool GripperDriver::try_open() {
  if (master_.open(options_.serial)) {
    opened_once_ = true;
    backoff_s_ = options_.reconnect_min_s;
    last_reply_ns_ = monotonic_ns();
    enter(Phase::kProbe, msg::LIFECYCLE_CONFIGURED);
    return true;
  }
  errors_.count(opened_once_ ? "reopen_failed" : "open_failed");
  reading_.state = opened_once_ ? msg::LIFECYCLE_ERROR : msg::LIFECYCLE_UNCONFIGURED;
  reading_.fault_name = opened_once_ ? "device_lost" : "device_not_found";
  next_due_ns_ = monotonic_ns() + s_to_ns(backoff_s_);
  backoff_s_ = std::min(options_.reconnect_max_s, 2.0 * backoff_s_);
  return true;
}

bool GripperDriver::step() {
  const int64_t now = monotonic_ns();
  bool estop = false;
  {
    const std::lock_guard lock(mutex_);
    estop = estop_;
  }
  // A stop not yet written goes out as soon as the device allows another request.
  const bool stop_due = estop && phase_ == Phase::kRunning && written_ && written_->rGTO &&
                        now >= reading_.last_request_end_ns + s_to_ns(options_.min_request_interval_s);
  if (now < next_due_ns_ && !stop_due) return false;
  if (phase_ == Phase::kClosed) return try_open();
  bool reactivate = false;
  {
    const std::lock_guard lock(mutex_);
    reactivate = reactivate_;
  }
  const bool activating = phase_ == Phase::kReset || phase_ == Phase::kActivate ||
                          phase_ == Phase::kWaitActivated || phase_ == Phase::kCalibrateOpen ||
                          phase_ == Phase::kCalibrateClose;
  if (reactivate && activating) {
    const std::lock_guard lock(mutex_);
    reactivate_ = false;  // already under way: a repeated request changes nothing
  } else if (reactivate && phase_ != Phase::kProbe) {
    errors_.count("reactivation");
    start_activation();
  }
  if (reading_.last_request_start_ns != 0) {
    const int64_t gap = now - reading_.last_request_start_ns;
    if (reading_.min_request_gap_ns == 0 || gap < reading_.min_request_gap_ns) reading_.min_request_gap_ns = gap;
  }
  reading_.last_request_start_ns = now;
  const double period_s = std::max(1.0 / options_.poll_rate_hz, options_.min_request_interval_s);
  next_due_ns_ = now + s_to_ns(period_s);
  ++reading_.transactions;
  const bool changed = transact(phase_);
  // The device's spacing runs from the end of this exchange (stamped once it has completed,
  // so a preemption before or during the write can only lengthen the gap) to the start of
  // the next request; transact() may have pushed next_due_ns_ further (reopen backoff).
  reading_.last_request_end_ns = monotonic_ns();
  next_due_ns_ = std::max(next_due_ns_, reading_.last_request_end_ns + s_to_ns(options_.min_request_interval_s));
  return changed;
}

bool GripperDriver::write_command(const CommandRegisters& command) {
  const Registers r = command.to_registers();
  uint16_t regs[kRegisterCount] = {};
  if (on_bus_outcome(master_.write_and_read_registers(kCommandAddress, kRegisterCount, r.data(), kStatusAddress,
                                                      kRegisterCount, regs))) {
    written_ = command;
    accept_status(regs, kRegisterCount);
  }
  return true;
}

bool GripperDriver::on_bus_outcome(BusOutcome outcome) {
  const int64_t now = monotonic_ns();
  if (outcome == BusOutcome::kOk) {
    last_reply_ns_ = now;
    reading_.state = nominal_state_;
    reading_.fault_name = !driver_fault_.empty() ? driver_fault_
                          : reading_.have_status ? std::string(fault_name(reading_.status.gFLT))
                                                 : std::string();
    return true;
  }
  errors_.count(outcome_name(outcome));
  if (outcome == BusOutcome::kDeviceLost) {
    master_.close();
    enter(Phase::kClosed, msg::LIFECYCLE_ERROR, "device_lost");
    next_due_ns_ = now + s_to_ns(backoff_s_);
    return false;
  }
  if (now - last_reply_ns_ > s_to_ns(options_.no_response_fault_s)) {
    reading_.state = msg::LIFECYCLE_ERROR;
    reading_.fault_name = "no_response";
  }
  return false;
}

void GripperDriver::accept_status(const uint16_t* regs, int count) {
  StatusRegisters s = StatusRegisters::from_registers(regs, count);
  if (count < kRegisterCount && reading_.have_status) {
    // The one-register activation poll: keep the rest of the last full read.
    s.gFLT = reading_.status.gFLT;
    s.kFLT = reading_.status.kFLT;
    s.gPR = reading_.status.gPR;
    s.gPO = reading_.status.gPO;
    s.gCU = reading_.status.gCU;
  }
  if (count == kRegisterCount && s.gFLT != 0 && s.gFLT != reading_.status.gFLT) {
    errors_.count("fault_" + std::string(fault_name(s.gFLT)));
  }
  reading_.have_status = true;
  reading_.status = s;
  reading_.stamp_ns = realtime_ns();
  reading_.closure = reading_.calibration.closure(s.gPO);
  reading_.current_A = Calibration::current_A(s.gCU);
  ++reading_.status_reads;
  if (count == kRegisterCount && is_major_fault(s.gFLT) && phase_ != Phase::kFaulted &&
      phase_ != Phase::kReset && phase_ != Phase::kActivate) {
    errors_.count("major_fault");
    enter(Phase::kFaulted, msg::LIFECYCLE_ERROR);
  }
  reading_.fault_name = driver_fault_.empty() ? std::string(fault_name(s.gFLT)) : driver_fault_;
}

bool GripperDriver::poll_status(int count) {
  uint16_t regs[kRegisterCount] = {};
  if (!on_bus_outcome(master_.read_input_registers(kStatusAddress, count, regs))) return true;
  accept_status(regs, count);
  return true;
}

bool GripperDriver::transact(Phase phase) {
  const int64_t in_phase_ns = monotonic_ns() - phase_start_ns_;
  switch (phase) {
    case Phase::kClosed:
      return false;
    case Phase::kProbe: {
      uint16_t regs[kRegisterCount] = {};
      if (!on_bus_outcome(master_.read_input_registers(kStatusAddress, kRegisterCount, regs))) return true;
      accept_status(regs, kRegisterCount);
      const StatusRegisters& s = reading_.status;
      if (is_major_fault(s.gFLT)) {
        enter(Phase::kFaulted, msg::LIFECYCLE_ERROR);
      } else if (s.activated()) {
        written_.reset();  // the last command is written again: the gripper holds it
        enter(Phase::kRunning, msg::LIFECYCLE_ACTIVE);
      } else if (options_.activate_on_start && !activated_once_) {
        start_activation();
      } else {
        enter(Phase::kIdle, msg::LIFECYCLE_INACTIVE, "not_activated");
      }
      return true;
    }
    case Phase::kReset:
    case Phase::kActivate: {
      const Registers r = (phase == Phase::kReset ? CommandRegisters::reset()
                                                  : CommandRegisters::activate()).to_registers();
      if (on_bus_outcome(master_.write_registers(kCommandAddress, kRegisterCount, r.data()))) {
        if (phase == Phase::kReset) {
          // rACT = 0 clears the gripper's faults (manual); the one-register activation poll
          // cannot show them, so the next full read is what reports one that persists.
          reading_.status.gFLT = 0;
          reading_.status.kFLT = 0;
        }
        enter(phase == Phase::kReset ? Phase::kActivate : Phase::kWaitActivated, msg::LIFECYCLE_INACTIVE);
      }
      return true;
    }
    case Phase::kWaitActivated: {
      uint16_t reg = 0;
      if (on_bus_outcome(master_.read_input_registers(kStatusAddress, 1, &reg))) {
        accept_status(&reg, 1);
        if ((reg >> 8) == kActivatedByte0) {
          activated_once_ = true;
          if (options_.measure_calibration) {
            enter(Phase::kCalibrateOpen, msg::LIFECYCLE_INACTIVE);
          } else {
            enter(Phase::kRunning, msg::LIFECYCLE_ACTIVE);
          }
          return true;
        }
      }
      if (in_phase_ns > s_to_ns(options_.activation_timeout_s)) {
        errors_.count("activation_timeout");
        enter(Phase::kFaulted, msg::LIFECYCLE_ERROR, "activation_timeout");
      }
      return true;
    }
    case Phase::kCalibrateOpen:
    case Phase::kCalibrateClose: {
      const bool closing = phase == Phase::kCalibrateClose;
      const Registers r = CommandRegisters::go_to(closing ? 255 : 0, 255, 0).to_registers();
      uint16_t regs[kRegisterCount] = {};
      if (on_bus_outcome(master_.write_and_read_registers(kCommandAddress, kRegisterCount, r.data(),
                                                          kStatusAddress, kRegisterCount, regs))) {
        accept_status(regs, kRegisterCount);
        const StatusRegisters& s = reading_.status;
        if (s.gPR == (closing ? 255 : 0) && s.gOBJ == ObjectStatus::kContactClosing) {
          errors_.count("calibration_blocked");
          enter(Phase::kFaulted, msg::LIFECYCLE_ERROR, "calibration_blocked");
        } else if (s.gPR == (closing ? 255 : 0) && s.gOBJ == ObjectStatus::kAtPosition) {
          if (!closing) {
            measured_open_raw_ = s.gPO;
            enter(Phase::kCalibrateClose, msg::LIFECYCLE_INACTIVE);
          } else if (s.gPO > measured_open_raw_) {
            reading_.calibration = Calibration(measured_open_raw_, s.gPO);
            written_.reset();
            enter(Phase::kRunning, msg::LIFECYCLE_ACTIVE);
          } else {
            enter(Phase::kFaulted, msg::LIFECYCLE_ERROR, "calibration_failed");
          }
        }
      }
      if (in_phase_ns > s_to_ns(options_.activation_timeout_s) && phase_ == phase) {
        enter(Phase::kFaulted, msg::LIFECYCLE_ERROR, "calibration_timeout");
      }
      return true;
    }
    case Phase::kRunning: {
      std::optional<DriverCommand> command;
      bool estop = false;
      {
        const std::lock_guard lock(mutex_);
        command = pending_;
        estop = estop_;
      }
      if (estop) {
        if (written_ && written_->rGTO) {
          CommandRegisters stop = *written_;
          stop.rGTO = false;
          return write_command(stop);
        }
        return poll_status(kRegisterCount);
      }
      if (command) {
        const CommandRegisters c = CommandRegisters::go_to(
            reading_.calibration.position_raw(command->closure),
            Calibration::speed_raw(command->speed), Calibration::force_raw(command->force));
        if (!written_ || !(*written_ == c)) return write_command(c);
      }
      return poll_status(kRegisterCount);
    }
    case Phase::kIdle:
    case Phase::kFaulted:
      return poll_status(kRegisterCount);
  }
  return false;
}

}  // namespace egomi::gripper
