// Implementation of one simulated Damiao motor (simulated_motor.hpp): frame handling,
// registers, state machine, command timeout and the joint's dynamics.
#include "services/dm/simulated_motor.hpp"

#include <algorithm>
#include <cmath>

namespace egomi::can::dm {

namespace {

constexpr uint8_t kRidHwVer = 13;
constexpr uint8_t kRidSwVer = 14;
constexpr uint8_t kRidCanBr = 35;
constexpr int64_t kMaxCatchUpNs = 2'000'000'000;  // longer gaps are skipped, not integrated

constexpr uint8_t rid(Register r) { return static_cast<uint8_t>(r); }

Payload register_reply(const RegisterMessage& request, uint32_t raw) {
  RegisterMessage reply = request;
  reply.raw = raw;
  return encode_register(reply);
}

}  // namespace

SimulatedMotor::SimulatedMotor(const MotorConfig& config, int64_t start_ns)
    : config_(config), esc_id_(config.id), mst_id_(config.master_id) {
  const MotorLimits l = model_limits(config.model);
  registers_[rid(Register::kMstId)] = config.master_id;
  registers_[rid(Register::kEscId)] = config.id;
  registers_[rid(Register::kTimeout)] = config.timeout_register;
  registers_[rid(Register::kCtrlMode)] = static_cast<uint32_t>(config.ctrl_mode);
  registers_[rid(Register::kPmax)] = float_bits(static_cast<float>(l.pmax_rad));
  registers_[rid(Register::kVmax)] = float_bits(static_cast<float>(l.vmax_rad_s));
  registers_[rid(Register::kTmax)] = float_bits(static_cast<float>(l.tmax_Nm));
  registers_[kRidHwVer] = 1;
  registers_[kRidSwVer] = 0x1305;
  registers_[kRidCanBr] = 4;  // Damiao's code for 1 Mbit/s
  const MotorPhysics& ph = config.physics;
  inertia_kg_m2_ = ph.inertia_kg_m2 > 0.0 ? ph.inertia_kg_m2 : 0.002 * l.tmax_Nm;
  // Semi-implicit Euler stays accurate while kd·dt/J and sqrt(kp/J)·dt stay small.
  double step_s = ph.step_s > 0.0 ? ph.step_s : 100e-6;
  step_s = std::min(step_s, 0.2 * inertia_kg_m2_ / (kKdMax_Nm_s_per_rad + ph.damping_kd_Nm_s_per_rad +
                                                    ph.friction_Nm_s_per_rad));
  step_s = std::min(step_s, 0.2 * std::sqrt(inertia_kg_m2_ / kKpMax_Nm_per_rad));
  step_ns_ = std::max<int64_t>(1000, static_cast<int64_t>(step_s * 1e9));
  position_rad_ = config.initial_position_rad;
  temp_mosfet_C_ = ph.ambient_C;
  temp_rotor_C_ = ph.ambient_C;
  time_ns_ = start_ns;
  last_command_ns_ = start_ns;
}

MotorLimits SimulatedMotor::limits() const {
  MotorLimits l;
  l.pmax_rad = bits_float(registers_.at(rid(Register::kPmax)));
  l.vmax_rad_s = bits_float(registers_.at(rid(Register::kVmax)));
  l.tmax_Nm = bits_float(registers_.at(rid(Register::kTmax)));
  return l;
}

ControlMode SimulatedMotor::ctrl_mode() const {
  return static_cast<ControlMode>(registers_.at(rid(Register::kCtrlMode)));
}

uint32_t SimulatedMotor::mode_offset() const {
  switch (ctrl_mode()) {
    case ControlMode::kMit: return kMitIdOffset;
    case ControlMode::kPositionVelocity: return kPositionVelocityIdOffset;
    case ControlMode::kVelocity: return kVelocityIdOffset;
    case ControlMode::kPositionForce: return kPositionForceIdOffset;
  }
  return kMitIdOffset;
}

std::optional<uint32_t> SimulatedMotor::register_raw(uint8_t r) const {
  const auto it = registers_.find(r);
  if (it == registers_.end()) return std::nullopt;
  return it->second;
}

bool SimulatedMotor::addressed(const CanFrame& frame) const {
  if (frame.fd || frame.extended || frame.remote || frame.error) return false;
  if (frame.id == kRegisterId) {
    return frame.len >= 2 && static_cast<uint16_t>(frame.data[0] | (frame.data[1] << 8)) == esc_id_;
  }
  return frame.id == esc_id_ || (mode_offset() != 0 && frame.id == esc_id_ + mode_offset());
}

std::optional<MotorReply> SimulatedMotor::handle(const CanFrame& frame, int64_t now_ns) {
  if (!addressed(frame)) return std::nullopt;
  advance(now_ns);
  ++counters_.frames;
  if (frame.id == kRegisterId) {
    const auto request = decode_register(frame.payload());
    if (!request) {
      ++counters_.malformed;
      return std::nullopt;
    }
    return on_register(*request, frame);
  }
  if (frame.len != 8) {
    ++counters_.malformed;
    return std::nullopt;
  }
  last_command_ns_ = now_ns;
  if (const auto special = decode_special(frame.payload())) return on_special(*special, now_ns);
  if (frame.id != esc_id_) {
    ++counters_.other_mode_frames;
  } else if (ctrl_mode() != ControlMode::kMit) {
    ++counters_.mit_ignored_mode;
  } else if (state_ != static_cast<uint8_t>(MotorState::kEnabled)) {
    ++counters_.mit_ignored_state;
  } else {
    command_ = decode_mit(std::span<const uint8_t, 8>(frame.data.data(), 8), limits());
    ++counters_.mit_applied;
  }
  return MotorReply{mst_id_, feedback()};
}

MotorReply SimulatedMotor::on_special(Special special, int64_t now_ns) {
  ++counters_.specials;
  const auto enabled = static_cast<uint8_t>(MotorState::kEnabled);
  const auto disabled = static_cast<uint8_t>(MotorState::kDisabled);
  switch (special) {
    case Special::kEnable:
      if (state_ == disabled) {
        state_ = enabled;
        command_ = MitCommand{};
        last_command_ns_ = now_ns;
      }
      break;
    case Special::kDisable:
      if (state_ == enabled) state_ = disabled;
      break;
    case Special::kSetZero:
      position_rad_ = 0.0;
      break;
    case Special::kClearError:
      clear_error(now_ns);
      break;
  }
  return MotorReply{mst_id_, feedback()};
}

std::optional<MotorReply> SimulatedMotor::on_register(const RegisterMessage& request, const CanFrame& frame) {
  ++counters_.register_requests;
  const uint16_t reply_id = mst_id_;
  switch (request.op) {
    case RegisterOp::kRead: {
      const auto raw = register_raw(request.rid);
      if (!raw) {
        ++counters_.unknown_registers;
        return std::nullopt;
      }
      return MotorReply{reply_id, register_reply(request, *raw)};
    }
    case RegisterOp::kWrite: {
      if (!register_raw(request.rid)) {
        ++counters_.unknown_registers;
        return std::nullopt;
      }
      if (!write_register(request.rid, request.raw)) ++counters_.rejected_writes;
      return MotorReply{reply_id, register_reply(request, *register_raw(request.rid))};
    }
    case RegisterOp::kSave: {
      esc_id_ = static_cast<uint16_t>(registers_.at(rid(Register::kEscId)));
      mst_id_ = static_cast<uint16_t>(registers_.at(rid(Register::kMstId)));
      Payload echo{};
      std::copy_n(frame.data.begin(), std::min<std::size_t>(frame.len, 8), echo.begin());
      return MotorReply{reply_id, echo};
    }
    case RegisterOp::kRefresh:
      return MotorReply{reply_id, feedback()};
  }
  return std::nullopt;
}

bool SimulatedMotor::write_register(uint8_t r, uint32_t raw) {
  switch (r) {
    case rid(Register::kMstId):
    case rid(Register::kEscId):
      if (raw == 0 || raw >= kRegisterId) return false;
      break;
    case rid(Register::kTimeout):
      break;
    case rid(Register::kCtrlMode):
      if (raw < 1 || raw > 4) return false;
      if (raw != registers_[r]) command_ = MitCommand{};  // a new mode starts limp
      break;
    case rid(Register::kPmax):
    case rid(Register::kVmax):
    case rid(Register::kTmax): {
      const float v = bits_float(raw);
      if (!std::isfinite(v) || v <= 0.0f) return false;
      break;
    }
    case kRidCanBr:
      if (raw > 4) return false;
      break;
    default:
      return false;  // read-only
  }
  registers_[r] = raw;
  return true;
}

Payload SimulatedMotor::feedback() const {
  Feedback f;
  f.state = state_;
  f.id_nibble = static_cast<uint8_t>(esc_id_ & 0xF);
  f.position_rad = position_rad_;
  f.velocity_rad_s = velocity_rad_s_;
  f.torque_Nm = torque_now();
  f.temp_mosfet_C = temp_mosfet_C_;
  f.temp_rotor_C = temp_rotor_C_;
  return encode_feedback(f, limits());
}

double SimulatedMotor::torque_now() const {
  const double tmax = limits().tmax_Nm;
  double tau = 0.0;
  if (state_ == static_cast<uint8_t>(MotorState::kEnabled)) {
    tau = command_.kp_Nm_per_rad * (command_.position_rad - position_rad_) +
          command_.kd_Nm_s_per_rad * (command_.velocity_rad_s - velocity_rad_s_) + command_.torque_Nm;
  } else if (state_ == static_cast<uint8_t>(MotorState::kLostCommunication)) {
    tau = -config_.physics.damping_kd_Nm_s_per_rad * velocity_rad_s_;
  }
  return std::clamp(tau, -tmax, tmax);
}

void SimulatedMotor::step(double dt_s) {
  const MotorPhysics& ph = config_.physics;
  const double tau = torque_now();
  // Viscous friction, plus Coulomb friction with stiction: a joint at rest stays at rest
  // while the torque does not exceed it (the protocol's 12-bit torque cannot encode 0 N·m
  // exactly, and without stiction a damped joint crept by that residue into its limits).
  const double driving = tau - ph.friction_Nm_s_per_rad * velocity_rad_s_;
  if (velocity_rad_s_ == 0.0 && std::abs(driving) <= ph.coulomb_friction_Nm) {
    return update_temperatures(tau, dt_s);
  }
  const double direction = velocity_rad_s_ != 0.0 ? (velocity_rad_s_ > 0.0 ? 1.0 : -1.0) : (driving > 0.0 ? 1.0 : -1.0);
  const double accel = (driving - direction * ph.coulomb_friction_Nm) / inertia_kg_m2_;
  const double v_next = velocity_rad_s_ + accel * dt_s;
  // Friction stops the joint; it never reverses it within a step.
  velocity_rad_s_ = (v_next > 0.0) != (direction > 0.0) && std::abs(driving) <= ph.coulomb_friction_Nm ? 0.0 : v_next;
  position_rad_ += velocity_rad_s_ * dt_s;
  update_temperatures(tau, dt_s);
}

void SimulatedMotor::update_temperatures(double tau, double dt_s) {
  const MotorPhysics& ph = config_.physics;
  const double abs_tau = std::abs(tau);
  temp_mosfet_C_ += (ph.ambient_C + ph.mosfet_C_per_Nm * abs_tau - temp_mosfet_C_) * dt_s / ph.mosfet_time_constant_s;
  temp_rotor_C_ += (ph.ambient_C + ph.rotor_C_per_Nm * abs_tau - temp_rotor_C_) * dt_s / ph.rotor_time_constant_s;
}

void SimulatedMotor::check_timeout(int64_t now_ns) {
  if (state_ != static_cast<uint8_t>(MotorState::kEnabled)) return;
  const uint32_t timeout = registers_.at(rid(Register::kTimeout));
  if (timeout == 0) return;
  const auto timeout_ns = static_cast<int64_t>(timeout) * 50'000;
  if (now_ns - last_command_ns_ >= timeout_ns) {
    state_ = static_cast<uint8_t>(MotorState::kLostCommunication);
    ++counters_.timeouts;
  }
}

void SimulatedMotor::advance(int64_t now_ns) {
  if (now_ns - time_ns_ > kMaxCatchUpNs) time_ns_ = now_ns - kMaxCatchUpNs;
  const double dt_s = static_cast<double>(step_ns_) * 1e-9;
  while (time_ns_ + step_ns_ <= now_ns) {
    check_timeout(time_ns_);
    step(dt_s);
    time_ns_ += step_ns_;
  }
  check_timeout(now_ns);
}

void SimulatedMotor::inject_fault(uint8_t code, int64_t now_ns) {
  advance(now_ns);
  state_ = static_cast<uint8_t>(code & 0xF);
}

void SimulatedMotor::clear_error(int64_t now_ns) {
  advance(now_ns);
  if (is_fault(state_)) state_ = static_cast<uint8_t>(MotorState::kDisabled);
}

MotorStatus SimulatedMotor::status() const {
  MotorStatus s;
  s.id = esc_id_;
  s.master_id = mst_id_;
  s.model = config_.model;
  s.state = state_;
  s.ctrl_mode = ctrl_mode();
  s.timeout_register = registers_.at(rid(Register::kTimeout));
  s.limits = limits();
  s.damping = state_ == static_cast<uint8_t>(MotorState::kLostCommunication);
  s.position_rad = position_rad_;
  s.velocity_rad_s = velocity_rad_s_;
  s.torque_Nm = torque_now();
  s.temp_mosfet_C = temp_mosfet_C_;
  s.temp_rotor_C = temp_rotor_C_;
  s.command = command_;
  s.last_command_ns = last_command_ns_;
  s.counters = counters_;
  return s;
}

}  // namespace egomi::can::dm
