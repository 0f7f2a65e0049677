// One simulated Damiao motor: the frames a real one accepts, its register map, its state
// machine and faults, its own command timeout, and a first-order joint under MIT PD control.
// Pure: frames in, reply payloads out, time passed in by the caller (CLOCK_MONOTONIC ns,
// non-decreasing); no bus, no clock, no thread. MotorBank puts several on one bus timeline.
//
// Frames it listens to (classic, standard id; anything else is not for it):
//   id + 0x000            MIT frames (8 bytes) and the special frames
//   id + offset(CTRL_MODE) the special frames, and that mode's commands (answered, not applied:
//                        the simulator implements MIT control only)
//   0x7FF, D0-D1 = id     register read / write / save / refresh
// Every accepted frame gets exactly one reply on MST_ID ("one send, one receive"): feedback,
// or for a read / write / save the register echo (D0-D3 of the request, value in D4-D7). A
// refresh (0xCC) is answered with feedback, as Damiao's refresh_motor_status expects.
//
// State machine (the D0 high nibble of feedback):
//   disabled --enable--> enabled --disable--> disabled
//   any --fault (injected, or TIMEOUT expiry = 0xD)--> fault code, latched
//   fault --clear error (0xFB)--> disabled   (enable and disable do not leave a fault)
// Torque: enabled in MIT mode applies τ = kp(p_des - p) + kd(v_des - v) + τ_ff, clamped to
// ±TMAX. Lost communication (0xD) damps: τ = -damping_kd·v. Disabled and other faults: no
// torque. Enable starts from a zero command (kp = kd = τ = 0, limp) until the first MIT frame.
// MIT frames while disabled, faulted or in another CTRL_MODE are answered but not applied.
//
// TIMEOUT (RID 9, units of 50 µs, 0 = off): enabled and no command frame (MIT, special or
// mode frame) for that long -> lost communication (0xD) and damping, latched until cleared.
//
// Registers: MST_ID, ESC_ID, TIMEOUT, CTRL_MODE, PMAX, VMAX, TMAX, plus hw_ver (13), sw_ver
// (14, read-only) and can_br (35). TIMEOUT, CTRL_MODE and the limits take effect at once
// (the limits rescale every later MIT frame and feedback); MST_ID and ESC_ID at the next save.
// Invalid writes (CTRL_MODE outside 1-4, non-finite or non-positive limits) keep the old
// value and the reply carries it. Unknown RIDs get no reply.
#pragma once

#include <cstdint>
#include <map>
#include <optional>

#include "services/can/can_frame.hpp"
#include "services/dm/motor_config.hpp"

namespace egomi::can::dm {

struct MotorReply {
  uint32_t id = 0;  // the master id
  Payload data{};
};

class SimulatedMotor {
 public:
  explicit SimulatedMotor(const MotorConfig& config, int64_t start_ns = 0);

  // True when the frame is one this motor listens to (see above).
  bool addressed(const CanFrame& frame) const;

  // Advances to now_ns, then applies the frame. nullopt: not for this motor, or no reply
  // (wrong length, unknown register).
  std::optional<MotorReply> handle(const CanFrame& frame, int64_t now_ns);

  // Integrates the joint up to now_ns at the fixed step; checks the command timeout.
  void advance(int64_t now_ns);

  // Latches a fault code (MotorState, e.g. kOverCurrent, kLostCommunication) at now_ns.
  void inject_fault(uint8_t code, int64_t now_ns);
  // What the clear-error frame does: a faulted motor becomes disabled.
  void clear_error(int64_t now_ns);

  MotorStatus status() const;
  uint16_t id() const { return esc_id_; }
  uint16_t master_id() const { return mst_id_; }
  uint8_t state() const { return state_; }
  MotorLimits limits() const;
  std::optional<uint32_t> register_raw(uint8_t rid) const;
  // The feedback payload a frame would get now.
  Payload feedback() const;

 private:
  void update_temperatures(double tau_Nm, double dt_s);
  MotorReply on_special(Special special, int64_t now_ns);
  std::optional<MotorReply> on_register(const RegisterMessage& request, const CanFrame& frame);
  bool write_register(uint8_t rid, uint32_t raw);
  void step(double dt_s);
  double torque_now() const;
  void check_timeout(int64_t now_ns);
  ControlMode ctrl_mode() const;
  uint32_t mode_offset() const;

  MotorConfig config_;
  uint16_t esc_id_;
  uint16_t mst_id_;
  std::map<uint8_t, uint32_t> registers_;
  uint8_t state_ = 0;
  MitCommand command_;
  double position_rad_ = 0.0;
  double velocity_rad_s_ = 0.0;
  double temp_mosfet_C_ = 25.0;
  double temp_rotor_C_ = 25.0;
  double inertia_kg_m2_ = 0.02;
  int64_t step_ns_ = 100'000;
  int64_t time_ns_ = 0;         // the model's own time, advanced in whole steps
  int64_t last_command_ns_ = 0;
  MotorCounters counters_;
};

}  // namespace egomi::can::dm
