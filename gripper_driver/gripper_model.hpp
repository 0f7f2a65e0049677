// A simulated Robotiq 2F-85, pure (no I/O, time passed in): what the real gripper does with
// the command registers and reports in the status registers. Activation takes
// activation_s and ends with the fingers open (the real sweep drops a held object); the
// fingers move towards rPR at a speed set by rSP (20 .. 150 mm/s over the 85 mm stroke);
// closing onto an object at object_raw stops them there with gOBJ = 2 and a current set
// by rFR; faults are injected on request and behave as the manual says: a major fault
// (0x0A-0x0F) stops the fingers and clears only with rACT 0 then 1; 0x05 while activating,
// 0x07 when rGTO comes without rACT; 0x09 after a second with no request while activated.
//
// Threading: not thread-safe; GripperSimulator serialises calls. Times are seconds on any
// monotonic clock, non-decreasing.
#pragma once

#include <optional>

#include "gripper_driver/robotiq_registers.hpp"

namespace egomi::gripper {

struct GripperModelOptions {
  uint8_t open_raw = 3;           // gPO fully open
  uint8_t closed_raw = 228;       // gPO fully closed with nothing between the fingers
  double activation_s = 1.5;      // rACT 0 -> 1 until gSTA = 3
  double stroke_mm = 85.0;
  double min_speed_mm_s = 20.0;   // rSP 0
  double max_speed_mm_s = 150.0;  // rSP 255
  std::optional<uint8_t> object_raw;  // closing stops here on contact
};

class GripperModel {
 public:
  explicit GripperModel(GripperModelOptions options = {});

  // A request arrived (any function code): keeps the no-communication watch.
  void on_request(double now_s);
  // FC16 or FC23 write of the command registers.
  void write_command(const CommandRegisters& command, double now_s);
  // Status as read now.
  StatusRegisters status(double now_s);
  const CommandRegisters& command() const { return command_; }
  double position_raw(double now_s);

  // Faults on request: a major code latches until rACT 0 -> 1; a minor code stays until
  // clear_fault().
  void inject_fault(uint8_t gflt, double now_s);
  void clear_fault() { minor_fault_ = 0; }
  void set_object_raw(std::optional<uint8_t> object_raw) { options_.object_raw = object_raw; }

 private:
  void advance(double now_s);
  double speed_raw_per_s() const;

  GripperModelOptions options_;
  CommandRegisters command_;
  ActivationStatus sta_ = ActivationStatus::kReset;
  ObjectStatus obj_ = ObjectStatus::kMoving;
  double activation_done_s_ = 0.0;
  double position_raw_ = 0.0;
  double last_s_ = 0.0;
  double last_request_s_ = -1.0;
  uint8_t major_fault_ = 0;
  uint8_t minor_fault_ = 0;
  uint8_t priority_fault_ = 0;
  bool no_communication_ = false;
};

}  // namespace egomi::gripper
