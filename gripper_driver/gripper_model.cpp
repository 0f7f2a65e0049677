// Simulated 2F-85 behaviour (see gripper_model.hpp).
#include "gripper_driver/gripper_model.hpp"

#include <algorithm>
#include <cmath>

namespace egomi::gripper {

GripperModel::GripperModel(GripperModelOptions options)
    : options_(options), position_raw_(options.open_raw) {}

double GripperModel::speed_raw_per_s() const {
  const double mm_s = options_.min_speed_mm_s +
                      (options_.max_speed_mm_s - options_.min_speed_mm_s) * command_.rSP / 255.0;
  return mm_s * (options_.closed_raw - options_.open_raw) / options_.stroke_mm;
}

void GripperModel::advance(double now_s) {
  const double dt = std::max(0.0, now_s - last_s_);
  last_s_ = std::max(last_s_, now_s);
  if (sta_ == ActivationStatus::kActivating) {
    if (now_s < activation_done_s_) return;
    sta_ = ActivationStatus::kActivated;
    position_raw_ = options_.open_raw;
    obj_ = ObjectStatus::kMoving;
    if (priority_fault_ == kFaultActionDelayed) priority_fault_ = 0;
    return;
  }
  if (sta_ != ActivationStatus::kActivated || major_fault_ != 0 || !command_.rGTO) return;
  if (obj_ == ObjectStatus::kContactClosing || obj_ == ObjectStatus::kContactOpening) {
    // Held: stays until the target moves away from the object.
    const bool releasing = command_.rPR < position_raw_ - 0.5;
    if (!releasing && obj_ == ObjectStatus::kContactClosing) return;
    obj_ = ObjectStatus::kMoving;
  }
  const double target = std::clamp<double>(command_.rPR, options_.open_raw, options_.closed_raw);
  const double step = speed_raw_per_s() * dt;
  const double before = position_raw_;
  if (std::abs(target - position_raw_) <= step) {
    position_raw_ = target;
  } else {
    position_raw_ += target > position_raw_ ? step : -step;
  }
  if (options_.object_raw && before <= *options_.object_raw && position_raw_ >= *options_.object_raw &&
      target > *options_.object_raw) {
    position_raw_ = *options_.object_raw;
    obj_ = ObjectStatus::kContactClosing;
    return;
  }
  obj_ = position_raw_ == target ? ObjectStatus::kAtPosition : ObjectStatus::kMoving;
}

void GripperModel::on_request(double now_s) {
  if (sta_ == ActivationStatus::kActivated && last_request_s_ >= 0.0 && now_s - last_request_s_ >= 1.0) {
    no_communication_ = true;
  }
  last_request_s_ = now_s;
}

void GripperModel::write_command(const CommandRegisters& command, double now_s) {
  advance(now_s);
  const bool was_active = command_.rACT;
  command_ = command;
  no_communication_ = false;
  if (!command.rACT) {
    sta_ = ActivationStatus::kReset;
    major_fault_ = 0;
    priority_fault_ = command.rGTO ? kFaultActivationBitNotSet : 0;
    obj_ = ObjectStatus::kMoving;
    return;
  }
  if (major_fault_ != 0) return;
  if (!was_active || sta_ == ActivationStatus::kReset) {
    sta_ = ActivationStatus::kActivating;
    activation_done_s_ = now_s + options_.activation_s;
  }
  priority_fault_ = (command.rGTO && sta_ == ActivationStatus::kActivating) ? kFaultActionDelayed : 0;
  if (sta_ == ActivationStatus::kActivated && obj_ == ObjectStatus::kAtPosition) obj_ = ObjectStatus::kMoving;
}

StatusRegisters GripperModel::status(double now_s) {
  advance(now_s);
  StatusRegisters s;
  s.gACT = command_.rACT;
  s.gGTO = command_.rGTO;
  s.gSTA = sta_;
  s.gOBJ = command_.rGTO ? obj_ : ObjectStatus::kMoving;
  if (major_fault_ != 0) {
    s.gFLT = major_fault_;
  } else if (priority_fault_ != 0) {
    s.gFLT = priority_fault_;
  } else if (minor_fault_ != 0) {
    s.gFLT = minor_fault_;
  } else if (no_communication_) {
    s.gFLT = kFaultNoCommunication;
  }
  s.gPR = command_.rPR;
  s.gPO = static_cast<uint8_t>(std::lround(position_raw_));
  if (obj_ == ObjectStatus::kContactClosing && command_.rGTO) {
    s.gCU = static_cast<uint8_t>(10 + command_.rFR / 4);
  } else if (obj_ == ObjectStatus::kMoving && command_.rGTO && sta_ == ActivationStatus::kActivated) {
    s.gCU = 8;
  }
  return s;
}

double GripperModel::position_raw(double now_s) {
  advance(now_s);
  return position_raw_;
}

void GripperModel::inject_fault(uint8_t gflt, double now_s) {
  advance(now_s);
  if (is_major_fault(gflt)) {
    major_fault_ = gflt;
  } else {
    minor_fault_ = gflt;
  }
}

}  // namespace egomi::gripper
