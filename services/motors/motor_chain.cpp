// The motor chain's control thread: start-up, homing, the cycle, safety (motor_chain.hpp).
#include "services/motors/motor_chain.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "services/can/can_error.hpp"
#include "services/core/clock.hpp"

namespace egomi::motors {

namespace dm = can::dm;

namespace {

constexpr int kRegisterAttempts = 3;
constexpr int kSuspectCycles = 2;
// Targets arriving further apart than this are treated as a new start, not a stream.
constexpr double kMaxTargetPeriod_s = 0.1;

bool finite_all(const std::array<double, kMaxMotorsPerChain>& values, std::size_t n) {
  return std::all_of(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n),
                     [](double v) { return std::isfinite(v); });
}

bool within(const std::array<double, kMaxMotorsPerChain>& values, std::size_t n, double hi) {
  return std::all_of(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n),
                     [hi](double v) { return v >= 0.0 && v <= hi; });
}

std::string motor_label(const MotorConfig& m) {
  return fmt::format("{} (id 0x{:02x})", m.joint, m.id);
}

}  // namespace

const char* lifecycle_name(ChainLifecycle lifecycle) {
  switch (lifecycle) {
    case ChainLifecycle::kConfigured: return "configured";
    case ChainLifecycle::kInactive: return "inactive";
    case ChainLifecycle::kActive: return "active";
    case ChainLifecycle::kError: return "error";
    case ChainLifecycle::kFinalized: return "finalized";
  }
  return "unknown";
}

MotorChain::MotorChain(ChainConfig config, std::unique_ptr<can::CanBus> bus, ErrorCounters& errors,
                       LoopMonitor& loop, StateCallback on_state)
    : config_(std::move(config)),
      bus_(std::move(bus)),
      loop_(loop),
      on_state_(std::move(on_state)),
      counters_(errors, config_.group),
      period_s_(1.0 / config_.rate_hz) {
  if (config_.has_home()) homing_plan_ = ChainHoming(config_);
  index_by_master_id_.fill(-1);
  state_.count = config_.motors.size();
  for (std::size_t i = 0; i < config_.motors.size(); ++i) {
    interpolators_[i] = JointInterpolator(config_.motors[i].max_velocity_rad_s,
                                          config_.motors[i].max_acceleration_rad_s2);
    index_by_master_id_[config_.motors[i].master_id & can::kStandardIdMask] = static_cast<int8_t>(i);
    state_.motors[i].limits = dm::model_limits(config_.motors[i].model);
  }
  state_.homed = !config_.has_home();
  published_ = state_;
}

MotorChain::~MotorChain() { stop(); }

void MotorChain::start() {
  std::vector<can::CanFilter> filters;
  for (const auto& m : config_.motors) filters.push_back({m.master_id, can::kStandardIdMask, false});
  if (!bus_->set_filters(filters)) {
    spdlog::warn("{}: receive filters not set on {}: {}", config_.group, bus_->name(), bus_->last_error());
  }
  thread_ = std::thread([this] { run(); });
}

void MotorChain::stop() {
  stop_requested_ = true;
  if (thread_.joinable()) thread_.join();
}

clockid_t MotorChain::control_thread_cpu_clock() const {
  clockid_t id{};
  pthread_getcpuclockid(const_cast<std::thread&>(thread_).native_handle(), &id);
  return id;
}

TargetResult MotorChain::set_targets(const JointTargets& t) {
  const std::size_t n = config_.motors.size();
  if (t.count != n) {
    counters_.target_wrong_count.increment();
    return TargetResult::kWrongCount;
  }
  if (!finite_all(t.position_rad, n) || !finite_all(t.effort_Nm, n) ||
      (t.use_gains && (!finite_all(t.kp_Nm_per_rad, n) || !finite_all(t.kd_Nm_s_per_rad, n)))) {
    counters_.target_not_finite.increment();
    return TargetResult::kNotFinite;
  }
  if (t.use_gains && (!within(t.kp_Nm_per_rad, n, dm::kKpMax_Nm_per_rad) ||
                      !within(t.kd_Nm_s_per_rad, n, dm::kKdMax_Nm_s_per_rad))) {
    counters_.target_gains_out_of_range.increment();
    return TargetResult::kGainsOutOfRange;
  }
  if (homing_) {
    counters_.command_while_homing.increment();
    return TargetResult::kIgnoredWhileHoming;
  }
  JointTargets clipped = t;
  bool clamped = false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& m = config_.motors[i];
    const double q = std::clamp(t.position_rad[i], m.min_rad, m.max_rad);
    clamped = clamped || q != t.position_rad[i];
    clipped.position_rad[i] = q;
    clipped.effort_Nm[i] = std::clamp(t.effort_Nm[i], -m.max_torque_Nm, m.max_torque_Nm);
  }
  if (clamped) counters_.target_clamped.increment();
  std::lock_guard lock(mutex_);
  pending_.targets = clipped;
  pending_.received_mono_ns = monotonic_ns();
  ++pending_.seq;
  return TargetResult::kAccepted;
}

void MotorChain::set_estop(bool engaged) { estop_ = engaged; }

void MotorChain::request_reset() { reset_requested_ = true; }

ChainSnapshot MotorChain::snapshot() const {
  std::lock_guard lock(mutex_);
  return published_;
}

int MotorChain::index_of_master(uint32_t id) const {
  return id <= can::kStandardIdMask ? index_by_master_id_[id] : -1;
}

bool MotorChain::sleep_until(int64_t deadline_mono_ns) {
  if (deadline_mono_ns <= monotonic_ns()) return !stop_requested_;  // late: no syscall
  sleep_until_monotonic_ns(deadline_mono_ns);
  return !stop_requested_;
}

// ---- start-up -------------------------------------------------------------------------------

bool MotorChain::register_transfer(std::size_t i, dm::RegisterOp op, dm::Register rid, uint32_t raw,
                                   uint32_t* reply_raw) {
  const auto& m = config_.motors[i];
  const dm::RegisterMessage request{static_cast<uint16_t>(m.id), op, static_cast<uint8_t>(rid), raw};
  const dm::Payload bytes = dm::encode_register(request);
  for (int attempt = 0; attempt < kRegisterAttempts; ++attempt) {
    if (!bus_->send(can::make_frame(dm::kRegisterId, bytes))) {
      counters_.send_failed.increment();
      continue;
    }
    const int64_t deadline = monotonic_ns() + s_to_ns(config_.register_timeout_s);
    can::CanFrame f;
    while (bus_->receive(&f, deadline) == can::RecvStatus::kFrame) {
      if (f.error) {
        handle_frame(f, monotonic_ns());
        continue;
      }
      if (f.id != m.master_id || f.len != 8) continue;
      if (!dm::is_register_reply(f.payload(), request)) continue;
      const auto reply = dm::decode_register(f.payload());
      if (reply_raw != nullptr && reply) *reply_raw = reply->raw;
      state_.motors[i].answered = true;
      state_.motors[i].last_reply_mono_ns = monotonic_ns();
      return true;
    }
    counters_.register_timeout.increment();
  }
  return false;
}

bool MotorChain::configure_motor(std::size_t i) {
  const auto& m = config_.motors[i];
  auto& r = state_.motors[i];
  uint32_t raw = 0;
  float pmax = 0, vmax = 0, tmax = 0;
  if (!register_transfer(i, dm::RegisterOp::kRead, dm::Register::kPmax, 0, &raw)) return false;
  pmax = dm::bits_float(raw);
  if (!register_transfer(i, dm::RegisterOp::kRead, dm::Register::kVmax, 0, &raw)) return false;
  vmax = dm::bits_float(raw);
  if (!register_transfer(i, dm::RegisterOp::kRead, dm::Register::kTmax, 0, &raw)) return false;
  tmax = dm::bits_float(raw);
  if (!(std::isfinite(pmax) && pmax > 0 && std::isfinite(vmax) && vmax > 0 && std::isfinite(tmax) &&
        tmax > 0)) {
    enter_error(fmt::format("{}: implausible PMAX/VMAX/TMAX {}/{}/{}", motor_label(m), pmax, vmax, tmax));
    return false;
  }
  r.limits = {pmax, vmax, tmax};
  const auto table = dm::model_limits(m.model);
  if (std::abs(table.pmax_rad - pmax) > 0.1 || std::abs(table.vmax_rad_s - vmax) > 0.1 ||
      std::abs(table.tmax_Nm - tmax) > 0.1) {
    spdlog::warn("{}: {} registers say PMAX/VMAX/TMAX {}/{}/{}, the {} table {}/{}/{}; using the registers",
                 config_.group, motor_label(m), pmax, vmax, tmax, dm::model_name(m.model),
                 table.pmax_rad, table.vmax_rad_s, table.tmax_Nm);
  }
  if (!register_transfer(i, dm::RegisterOp::kRead, dm::Register::kCtrlMode, 0, &raw)) return false;
  if (raw != static_cast<uint32_t>(dm::ControlMode::kMit)) {
    spdlog::warn("{}: {} was in control mode {}, setting MIT", config_.group, motor_label(m), raw);
    const auto mit = static_cast<uint32_t>(dm::ControlMode::kMit);
    if (!register_transfer(i, dm::RegisterOp::kWrite, dm::Register::kCtrlMode, mit, &raw)) return false;
    if (raw != mit) {
      enter_error(fmt::format("{}: CTRL_MODE stays {} after writing MIT", motor_label(m), raw));
      return false;
    }
  }
  const auto timeout_units =
      static_cast<uint32_t>(std::lround(config_.motor_timeout_s / dm::kTimeoutRegisterUnit_s));
  return register_transfer(i, dm::RegisterOp::kWrite, dm::Register::kTimeout, timeout_units, &raw);
}

bool MotorChain::configure_motors() {
  std::string missing;
  for (std::size_t i = 0; i < config_.motors.size(); ++i) {
    if (stop_requested_) return false;
    if (!configure_motor(i)) {
      if (state_.lifecycle == ChainLifecycle::kError) return false;
      missing += (missing.empty() ? "" : ", ") + motor_label(config_.motors[i]);
    }
  }
  if (!missing.empty()) {
    state_.message = "waiting for motors: " + missing;
    return false;
  }
  state_.message.clear();
  return true;
}

// Sends a special frame to every motor and waits for each one's feedback.
bool MotorChain::special_all(dm::Special special) {
  const dm::Payload bytes = dm::encode_special(special);
  replied_.fill(false);
  for (std::size_t i = 0; i < config_.motors.size(); ++i) {
    if (!bus_->send(can::make_frame(config_.motors[i].id + dm::kMitIdOffset, bytes))) {
      counters_.send_failed.increment();
    }
  }
  const int64_t deadline = monotonic_ns() + s_to_ns(config_.register_timeout_s);
  can::CanFrame f;
  const auto all_replied = [&] {
    return std::all_of(replied_.begin(), replied_.begin() + static_cast<std::ptrdiff_t>(config_.motors.size()),
                       [](bool b) { return b; });
  };
  while (!all_replied() && bus_->receive(&f, deadline) == can::RecvStatus::kFrame) {
    handle_frame(f, monotonic_ns());
  }
  return all_replied();
}

// ---- the cycle ------------------------------------------------------------------------------

void MotorChain::run() {
  if (config_.realtime_priority > 0) {
    const sched_param param{config_.realtime_priority};
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err != 0) {
      spdlog::warn("{}: control thread stays at normal priority: SCHED_FIFO {} refused: {} "
                   "(needs CAP_SYS_NICE or LimitRTPRIO)",
                   config_.group, config_.realtime_priority, std::strerror(err));
    }
  }
  state_.lifecycle = ChainLifecycle::kConfigured;
  state_.message = "configuring";
  publish();
  int64_t next_mono_ns = monotonic_ns();
  while (!stop_requested_) {
    if (state_.lifecycle == ChainLifecycle::kConfigured) {
      if (configure_motors()) {
        state_.lifecycle = ChainLifecycle::kInactive;
        spdlog::info("{}: every motor answered on {}", config_.group, bus_->name());
      }
      if (state_.lifecycle == ChainLifecycle::kInactive) {
        if (special_all(dm::Special::kEnable)) {
          armed_after_mono_ns_ = monotonic_ns();
          tracking_ = false;
          enable_done();
          // The motors' own TIMEOUT runs from their enable: the first damping frames go out
          // now, not after the logging and publishing below (a slow host took longer than
          // the 50 ms and the first motor enabled reported lost communication).
          cycle(monotonic_ns());
          if (!config_.has_home()) {
            spdlog::info("{}: enabled, damping until the first command", config_.group);
          } else if (state_.lifecycle == ChainLifecycle::kInactive && !homing_plan_.moving()) {
            spdlog::info("{}: enabled, checking every joint is inside its limits before homing",
                         config_.group);
          }
        } else {
          state_.lifecycle = ChainLifecycle::kConfigured;
          state_.message = "enable not acknowledged by every motor";
        }
      }
      publish();
      if (state_.lifecycle == ChainLifecycle::kConfigured) {
        if (!sleep_until(monotonic_ns() + s_to_ns(config_.startup_retry_s))) break;
      }
      next_mono_ns = monotonic_ns();
      continue;
    }
    if (reset_requested_.exchange(false)) {
      if (state_.lifecycle != ChainLifecycle::kError) {
        spdlog::info("{}: reset ignored in state {} (only the error state is reset)", config_.group,
                     lifecycle_name(state_.lifecycle));
        continue;
      }
      spdlog::warn("{}: reset requested: clearing errors, re-reading registers, re-enabling",
                   config_.group);
      special_all(dm::Special::kClearError);
      special_all(dm::Special::kDisable);
      for (std::size_t i = 0; i < config_.motors.size(); ++i) state_.motors[i].answered = false;
      state_.lifecycle = ChainLifecycle::kConfigured;
      state_.message = "reset: configuring";
      continue;
    }
    const int64_t start_ns = monotonic_ns();
    cycle(start_ns);
    loop_.record(ns_to_s(monotonic_ns() - start_ns));
    next_mono_ns += s_to_ns(period_s_);
    const int64_t now = monotonic_ns();
    if (next_mono_ns < now - s_to_ns(period_s_)) next_mono_ns = now;  // late: no catch-up burst
    if (!sleep_until(next_mono_ns)) break;
  }
  shutdown_motors();
}

void MotorChain::cycle(int64_t now_mono_ns) {
  bool damping = true;
  build_commands(now_mono_ns, &damping);
  state_.damping = damping;
  exchange(now_mono_ns);
  check_safety(monotonic_ns());
  if (homing_plan_.active()) advance_homing();
  ++state_.cycle;
  publish();
}

void MotorChain::build_commands(int64_t now_mono_ns, bool* damping) {
  const std::size_t n = config_.motors.size();
  const bool estop = estop_.load();
  if (estop != estop_seen_) {
    spdlog::warn("{}: e-stop {}", config_.group, estop ? "ENGAGED: damping" : "released");
    estop_seen_ = estop;
    if (!estop) armed_after_mono_ns_ = now_mono_ns;  // move again only on a newer command
  }
  state_.estop = estop;
  if (estop) {
    tracking_ = false;  // not a command timeout: the e-stop holds damping
    holding_home_ = false;
  }
  {
    std::lock_guard lock(mutex_);
    if (pending_.seq != applied_seq_ && homing_plan_.active()) {
      applied_seq_ = pending_.seq;  // came in as homing started: set_targets refuses the later ones
    } else if (pending_.seq != applied_seq_ && pending_.received_mono_ns > armed_after_mono_ns_) {
      applied_seq_ = pending_.seq;
      const double since_last_s = ns_to_s(pending_.received_mono_ns - last_target_mono_ns_);
      const bool stream = tracking_ && since_last_s <= kMaxTargetPeriod_s;
      active_targets_ = pending_.targets;
      last_command_mono_ns_ = pending_.received_mono_ns;
      if (!stream) {
        for (std::size_t i = 0; i < n; ++i) interpolators_[i].reset(state_.motors[i].position_rad);
      }
      const double segment_s = stream ? std::max(since_last_s, period_s_) : kMaxTargetPeriod_s / 2;
      for (std::size_t i = 0; i < n; ++i) interpolators_[i].set_target(active_targets_.position_rad[i], segment_s);
      last_target_mono_ns_ = pending_.received_mono_ns;
      tracking_ = true;
      holding_home_ = false;
    }
  }
  const bool fresh = last_command_mono_ns_ > armed_after_mono_ns_ &&
                     now_mono_ns - last_command_mono_ns_ <= s_to_ns(config_.command_timeout_s);
  if (tracking_ && !fresh) {
    counters_.command_timeout.increment();
    spdlog::warn("{}: no command for {} s: damping", config_.group, config_.command_timeout_s);
    state_.command_timed_out = true;
    tracking_ = false;
  }
  if (tracking_) state_.command_timed_out = false;
  const bool active = state_.lifecycle == ChainLifecycle::kActive && !estop;
  const bool track = active && tracking_;
  const bool hold = active && !tracking_ && holding_home_;
  const bool to_home = homing_plan_.moving() && !estop;
  if (to_home) homing_plan_.step();
  *damping = !(track || hold || to_home);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& m = config_.motors[i];
    if (to_home || hold) {
      const Setpoint sp = to_home ? homing_plan_.setpoint(i) : Setpoint{*m.home_rad, 0.0};
      state_.setpoints[i] = sp;
      commands_[i] = {m.direction * (sp.position_rad - m.offset_rad), m.direction * sp.velocity_rad_s,
                      m.kp_Nm_per_rad, m.kd_Nm_s_per_rad, 0.0};
    } else if (track) {
      Setpoint sp = interpolators_[i].step(period_s_);
      sp.position_rad = std::clamp(sp.position_rad, m.min_rad, m.max_rad);
      state_.setpoints[i] = sp;
      const double kp = active_targets_.use_gains ? active_targets_.kp_Nm_per_rad[i] : m.kp_Nm_per_rad;
      const double kd = active_targets_.use_gains ? active_targets_.kd_Nm_s_per_rad[i] : m.kd_Nm_s_per_rad;
      commands_[i] = {m.direction * (sp.position_rad - m.offset_rad), m.direction * sp.velocity_rad_s, kp, kd,
                      m.direction * active_targets_.effort_Nm[i]};
    } else {
      state_.setpoints[i] = {state_.motors[i].position_rad, 0.0};
      commands_[i] = dm::damping_command(m.damping_kd_Nm_s_per_rad);
    }
  }
}

void MotorChain::exchange(int64_t now_mono_ns) {
  const std::size_t n = config_.motors.size();
  // Replies that came after their cycle's deadline still carry a valid reading, but they must
  // not stand in for this cycle's replies.
  can::CanFrame f;
  while (bus_->receive(&f, 0) == can::RecvStatus::kFrame) handle_frame(f, monotonic_ns());
  replied_.fill(false);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& m = config_.motors[i];
    const dm::Payload bytes = dm::encode_mit(commands_[i], state_.motors[i].limits);
    sent_mono_ns_[i] = monotonic_ns();
    if (!bus_->send(can::make_frame(m.id + dm::kMitIdOffset, bytes))) {
      counters_.send_failed.increment();
      replied_[i] = true;  // nothing to wait for; the motor's silence is caught by motor_lost_s
    }
  }
  const int64_t reply_timeout_ns = s_to_ns(config_.reply_timeout_s);
  // The cycle does not wait into the next one (reply_timeout_s is shorter than a period in
  // every validated config; a benchmark that runs the chain flat out sets it longer).
  const int64_t cycle_end_ns = now_mono_ns + std::max(s_to_ns(period_s_ * 0.95), reply_timeout_ns);
  std::size_t waiting = static_cast<std::size_t>(std::count(replied_.begin(), replied_.begin() + static_cast<std::ptrdiff_t>(n), false));
  while (waiting > 0) {
    int64_t deadline = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!replied_[i]) deadline = std::max(deadline, sent_mono_ns_[i] + reply_timeout_ns);
    }
    deadline = std::min(deadline, cycle_end_ns);
    const auto status = bus_->receive(&f, deadline);
    if (status == can::RecvStatus::kTimeout) break;
    if (status == can::RecvStatus::kError) {
      counters_.receive_failed.increment();
      break;
    }
    handle_frame(f, monotonic_ns());
    waiting = static_cast<std::size_t>(std::count(replied_.begin(), replied_.begin() + static_cast<std::ptrdiff_t>(n), false));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!replied_[i]) {
      ++state_.motors[i].lost_replies;
      counters_.lost_reply.increment();
    }
  }
}

void MotorChain::handle_frame(const can::CanFrame& f, int64_t now_mono_ns) {
  if (f.error) {
    counters_.error_frame.increment();
    const can::CanErrorInfo info = can::decode_error_frame(f);
    if (info.error_passive) counters_.error_passive.increment();
    if (info.lost_arbitration) counters_.lost_arbitration.increment();
    if (info.bus_off) {
      counters_.bus_off.increment();
      enter_error("bus-off on " + bus_->name());
    }
    return;
  }
  const int index = f.extended || f.remote ? -1 : index_of_master(f.id);
  if (index < 0) {
    counters_.unexpected_frame.increment();
    return;
  }
  if (f.len != 8 || f.fd) {
    counters_.malformed_reply.increment();
    return;
  }
  const auto i = static_cast<std::size_t>(index);
  const auto& m = config_.motors[i];
  auto& r = state_.motors[i];
  const dm::Feedback fb = dm::decode_feedback(std::span<const uint8_t, 8>(f.data.data(), 8), r.limits);
  // Matched by CAN id; the id nibble in D0 only has to agree (a frame of another device on
  // this master id, or noise, mostly does not).
  if (fb.id_nibble != (m.id & 0xF)) {
    counters_.feedback_id_mismatch.increment();
    return;
  }
  r.answered = true;
  r.last_reply_mono_ns = now_mono_ns;
  r.last_reply_stamp_ns = f.stamp_ns != 0 ? f.stamp_ns : realtime_ns();
  r.position_rad = m.direction * fb.position_rad + m.offset_rad;
  r.velocity_rad_s = m.direction * fb.velocity_rad_s;
  r.torque_Nm = m.direction * fb.torque_Nm;
  r.temp_mosfet_C = fb.temp_mosfet_C;
  r.temp_rotor_C = fb.temp_rotor_C;
  r.state = fb.state;
  state_.stamp_ns = std::max(state_.stamp_ns, r.last_reply_stamp_ns);
  replied_[i] = true;
}

void MotorChain::check_safety(int64_t now_mono_ns) {
  if (state_.lifecycle == ChainLifecycle::kError) return;
  for (std::size_t i = 0; i < config_.motors.size(); ++i) {
    const auto& m = config_.motors[i];
    const auto& r = state_.motors[i];
    if (now_mono_ns - r.last_reply_mono_ns > s_to_ns(config_.motor_lost_s)) {
      counters_.motor_lost.increment();
      return enter_error(fmt::format("{}: no reply for {:.3f} s", motor_label(m),
                                     ns_to_s(now_mono_ns - r.last_reply_mono_ns)));
    }
    // A fault or a position beyond the limits must be seen in two consecutive cycles: one
    // corrupt frame that happens to pass the id checks does not stop the robot, a real fault
    // (reported in every reply) stops it one cycle later.
    const bool fault = dm::is_fault(r.state);
    const bool enabled = state_.lifecycle == ChainLifecycle::kActive || homing_plan_.active();
    const bool disabled = enabled && r.state == static_cast<uint8_t>(dm::MotorState::kDisabled);
    const bool beyond = r.position_rad < m.min_rad - config_.limit_margin_rad ||
                        r.position_rad > m.max_rad + config_.limit_margin_rad;
    suspect_cycles_[i] = fault || disabled || beyond ? suspect_cycles_[i] + 1 : 0;
    if (suspect_cycles_[i] < kSuspectCycles) continue;
    if (fault) {
      counters_.motor_fault.increment();
      return enter_error(fmt::format("{}: {}", motor_label(m), dm::state_name(r.state)));
    }
    if (disabled) {
      counters_.motor_fault.increment();
      return enter_error(fmt::format("{}: disabled itself while active", motor_label(m)));
    }
    counters_.limit_exceeded.increment();
    return enter_error(fmt::format("{}: at {:.3f} rad, outside [{:.3f}, {:.3f}] by more than {:.3f}",
                                   motor_label(m), r.position_rad, m.min_rad, m.max_rad,
                                   config_.limit_margin_rad));
  }
}

// ---- homing ---------------------------------------------------------------------------------

void MotorChain::enable_done() {
  holding_home_ = false;
  if (!config_.has_home()) {
    state_.lifecycle = ChainLifecycle::kActive;
    state_.homed = true;
    return;
  }
  state_.lifecycle = ChainLifecycle::kInactive;
  state_.homed = false;
  homing_ = true;
  homing_plan_.begin();
  advance_homing();  // the enable replies are the first reading
}

ChainHoming::Readings MotorChain::homing_readings() const {
  ChainHoming::Readings readings{};
  for (std::size_t i = 0; i < config_.motors.size(); ++i) {
    readings[i] = {replied_[i], state_.motors[i].position_rad, state_.motors[i].limits.pmax_rad};
  }
  return readings;
}

// After each cycle's replies while homing.
void MotorChain::advance_homing() {
  const ChainHoming::Readings readings = homing_readings();
  const bool was_moving = homing_plan_.moving();
  const ChainHoming::Outcome outcome = homing_plan_.after_replies(readings, state_.estop);
  state_.home_remaining_rad = homing_plan_.remaining_rad(readings);
  state_.message = fmt::format("homing: {:.2f} rad to go", state_.home_remaining_rad);
  if (outcome == ChainHoming::Outcome::kRefused) {
    counters_.homing_refused.increment();
    return enter_error(homing_plan_.refusal());
  }
  if (outcome == ChainHoming::Outcome::kHomed) return finish_homing();
  if (homing_plan_.moving() && !was_moving) {
    spdlog::info("{}: homing from inside the limits: {:.3f} rad to go, {:.1f} s along a straight line",
                 config_.group, state_.home_remaining_rad, homing_plan_.duration_s());
  }
}

void MotorChain::finish_homing() {
  // Commands that slipped in before this are not applied (set_targets refused the others).
  armed_after_mono_ns_ = monotonic_ns();
  homing_ = false;
  holding_home_ = true;
  state_.homed = true;
  state_.message.clear();
  state_.lifecycle = ChainLifecycle::kActive;
  spdlog::info("{}: at home (every joint within {} rad of it), holding it until the first command",
               config_.group, config_.home_tolerance_rad);
}

// ---- faults and stop ------------------------------------------------------------------------

void MotorChain::enter_error(const std::string& why) {
  if (state_.lifecycle != ChainLifecycle::kError) {
    spdlog::error("{}: {}; every motor damped until an explicit reset (./egomi motor-reset)",
                  config_.group, why);
  }
  state_.lifecycle = ChainLifecycle::kError;
  state_.message = why;
  suspect_cycles_.fill(0);
  tracking_ = false;
  holding_home_ = false;
  homing_plan_.cancel();
  homing_ = false;
  armed_after_mono_ns_ = monotonic_ns();
}

void MotorChain::publish() {
  state_.homing = homing_plan_.active();
  {
    std::lock_guard lock(mutex_);
    published_ = state_;
  }
  if (on_state_) on_state_(state_);
}

void MotorChain::shutdown_motors() {
  const bool enabled = state_.lifecycle == ChainLifecycle::kActive ||
                       state_.lifecycle == ChainLifecycle::kError || homing_plan_.active();
  homing_plan_.cancel();
  homing_ = false;
  holding_home_ = false;
  if (enabled) {
    tracking_ = false;
    const auto cycles = static_cast<int64_t>(std::ceil(config_.stop_damping_s / period_s_));
    int64_t next = monotonic_ns();
    for (int64_t k = 0; k < cycles; ++k) {
      cycle(monotonic_ns());
      next += s_to_ns(period_s_);
      sleep_until_monotonic_ns(next);
    }
  }
  if (!special_all(dm::Special::kDisable)) {
    spdlog::warn("{}: not every motor acknowledged disable", config_.group);
  }
  state_.lifecycle = ChainLifecycle::kFinalized;
  state_.message = "stopped";
  publish();
  spdlog::info("{}: motors damped and disabled", config_.group);
}

}  // namespace egomi::motors
