// Implementation of the simulated bus of motors (motor_bank.hpp): routing, reply timing,
// drop and garbage injection.
#include "services/dm/motor_bank.hpp"

#include <algorithm>
#include <utility>

namespace egomi::can::dm {

namespace {

CanFrame classic_frame(uint32_t id, const uint8_t* bytes, std::size_t len) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(std::min(len, kClassicMaxLen));
  std::copy_n(bytes, f.len, f.data.begin());
  return f;
}

}  // namespace

MotorBank::MotorBank(BankOptions options, int64_t start_ns)
    : options_(std::move(options)),
      timeline_(options_.bitrate_bps, options_.timing),
      rng_(options_.seed),
      latency_ns_(static_cast<int64_t>(std::max(0.0, options_.reply_latency_s) * 1e9)) {
  motors_.reserve(options_.motors.size());
  for (const auto& config : options_.motors) motors_.push_back(Slot{SimulatedMotor(config, start_ns)});
}

MotorBank::Slot* MotorBank::slot(uint16_t id) {
  for (auto& s : motors_) {
    if (s.motor.id() == id) return &s;
  }
  return nullptr;
}

const MotorBank::Slot* MotorBank::slot(uint16_t id) const {
  for (const auto& s : motors_) {
    if (s.motor.id() == id) return &s;
  }
  return nullptr;
}

SimulatedMotor* MotorBank::motor(uint16_t id) {
  Slot* s = slot(id);
  return s != nullptr ? &s->motor : nullptr;
}

bool MotorBank::should_drop(Slot& s) {
  if (s.drop_next > 0) {
    --s.drop_next;
    return true;
  }
  if (s.drop_rate > 0.0) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    return u(rng_) < s.drop_rate;
  }
  return false;
}

std::vector<TimedFrame> MotorBank::handle(const CanFrame& frame, int64_t now_ns) {
  std::vector<TimedFrame> out;
  ++counters_.frames_seen;
  const int64_t command_end_ns = timeline_.occupy(frame, now_ns);
  for (auto& s : motors_) {
    if (!s.motor.addressed(frame)) continue;
    const auto reply = s.motor.handle(frame, command_end_ns);
    if (!reply) return out;
    if (should_drop(s)) {
      ++s.dropped;
      ++counters_.replies_dropped;
      return out;
    }
    TimedFrame t;
    t.frame = classic_frame(reply->id, reply->data.data(), reply->data.size());
    t.send_ns = timeline_.occupy(t.frame, command_end_ns + latency_ns_);
    ++s.replies;
    ++counters_.replies;
    out.push_back(t);
    return out;
  }
  ++counters_.not_addressed;
  return out;
}

void MotorBank::advance(int64_t now_ns) {
  for (auto& s : motors_) s.motor.advance(now_ns);
}

bool MotorBank::inject_fault(uint16_t id, uint8_t code, int64_t now_ns) {
  Slot* s = slot(id);
  if (s == nullptr) return false;
  s->motor.inject_fault(code, now_ns);
  return true;
}

bool MotorBank::clear_error(uint16_t id, int64_t now_ns) {
  Slot* s = slot(id);
  if (s == nullptr) return false;
  s->motor.clear_error(now_ns);
  return true;
}

bool MotorBank::drop_next_replies(uint16_t id, int n) {
  Slot* s = slot(id);
  if (s == nullptr) return false;
  s->drop_next = std::max(0, n);
  return true;
}

bool MotorBank::set_drop_rate(uint16_t id, double fraction) {
  Slot* s = slot(id);
  if (s == nullptr) return false;
  s->drop_rate = std::clamp(fraction, 0.0, 1.0);
  return true;
}

void MotorBank::clear_injections(int64_t now_ns) {
  for (auto& s : motors_) {
    s.motor.clear_error(now_ns);
    s.drop_next = 0;
    s.drop_rate = 0.0;
  }
}

uint32_t MotorBank::garbage_master_id() {
  if (motors_.empty()) return 0x11;
  std::uniform_int_distribution<std::size_t> pick(0, motors_.size() - 1);
  return motors_[pick(rng_)].motor.master_id();
}

std::vector<TimedFrame> MotorBank::garbage(int n, int64_t now_ns) {
  std::vector<TimedFrame> out;
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < n; ++i) {
    uint8_t bytes[8];
    for (auto& b : bytes) b = static_cast<uint8_t>(byte(rng_));
    const auto kind = static_cast<GarbageKind>(garbage_index_++ % 3);
    CanFrame f;
    switch (kind) {
      case GarbageKind::kRandomOnMasterId:
        f = classic_frame(garbage_master_id(), bytes, 8);
        break;
      case GarbageKind::kWrongLength: {
        std::uniform_int_distribution<std::size_t> len(1, 7);
        f = classic_frame(garbage_master_id(), bytes, len(rng_));
        break;
      }
      case GarbageKind::kUnknownId: {
        std::uniform_int_distribution<uint32_t> id(0x600, 0x6FF);
        f = classic_frame(id(rng_), bytes, 8);
        break;
      }
    }
    TimedFrame t;
    t.frame = f;
    t.send_ns = timeline_.occupy(f, now_ns);
    out.push_back(t);
    ++counters_.garbage_frames;
  }
  return out;
}

std::vector<MotorStatus> MotorBank::status() const {
  std::vector<MotorStatus> out;
  out.reserve(motors_.size());
  for (const auto& s : motors_) {
    MotorStatus st = s.motor.status();
    st.replies = s.replies;
    st.replies_dropped = s.dropped;
    out.push_back(st);
  }
  return out;
}

std::optional<MotorStatus> MotorBank::status(uint16_t id) const {
  const Slot* s = slot(id);
  if (s == nullptr) return std::nullopt;
  MotorStatus st = s->motor.status();
  st.replies = s->replies;
  st.replies_dropped = s->dropped;
  return st;
}

}  // namespace egomi::can::dm
