// BusWatch: see bus_watch.hpp.
#include "tests/integration/deploy_faults/bus_watch.hpp"

#include <algorithm>

#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"
#include "services/dm/dm_protocol.hpp"

namespace egomi::testing {

namespace {
constexpr std::size_t kMaxFrames = 2'000'000;
}

BusWatch::BusWatch(const std::string& bus_url, std::map<uint32_t, uint32_t> master_by_motor)
    : url_(bus_url), master_by_motor_(std::move(master_by_motor)), bus_(can::open_bus(bus_url)) {
  for (const auto& [motor, master] : master_by_motor_) motor_by_master_[master] = motor;
  thread_ = std::thread([this] { run(); });
}

BusWatch::~BusWatch() {
  stop_ = true;
  thread_.join();
}

void BusWatch::run() {
  const auto limits = can::dm::model_limits(can::dm::MotorModel::kDM4340);
  while (!stop_) {
    can::CanFrame f;
    if (bus_->receive(&f, monotonic_ns() + 50'000'000) != can::RecvStatus::kFrame) continue;
    if (f.error || f.remote || f.extended || f.len != 8) continue;
    const std::span<const uint8_t, 8> data(f.data.data(), 8);
    const int64_t now_ns = monotonic_ns();
    if (const auto master = motor_by_master_.find(f.id); master != motor_by_master_.end()) {
      const uint8_t state = can::dm::decode_feedback(data, limits).state;
      const std::lock_guard lock(mutex_);
      if (can::dm::is_fault(state) && faults_.size() < kMaxFrames) faults_.push_back({now_ns, master->second, state});
      continue;
    }
    if (master_by_motor_.count(f.id) == 0 || can::dm::decode_special(data)) continue;  // not ours; enable, disable, clear error
    const can::dm::MitCommand c = can::dm::decode_mit(data, limits);
    const std::lock_guard lock(mutex_);
    if (frames_.size() < kMaxFrames) frames_.push_back({now_ns, f.id, c.kp_Nm_per_rad});
  }
}

std::optional<int64_t> BusWatch::all_damped_after(int64_t t_mono_ns) const {
  const std::lock_guard lock(mutex_);
  std::map<uint32_t, int64_t> first;
  for (const auto& f : frames_) {
    if (f.receive_mono_ns <= t_mono_ns || f.kp != 0.0 || first.count(f.motor_id) != 0) continue;
    first[f.motor_id] = f.receive_mono_ns;
    if (first.size() == master_by_motor_.size()) return f.receive_mono_ns;
  }
  return std::nullopt;
}

std::optional<int64_t> BusWatch::first_damped_after(int64_t t_mono_ns) const {
  const std::lock_guard lock(mutex_);
  for (const auto& f : frames_) {
    if (f.receive_mono_ns > t_mono_ns && f.kp == 0.0) return f.receive_mono_ns;
  }
  return std::nullopt;
}

std::size_t BusWatch::controlled_after(int64_t t_mono_ns) const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& f : frames_) n += f.receive_mono_ns > t_mono_ns && f.kp > 0.0 ? 1 : 0;
  return n;
}

std::size_t BusWatch::cycles_controlled_between(int64_t from_mono_ns, int64_t to_mono_ns) const {
  const std::lock_guard lock(mutex_);
  std::map<uint32_t, std::size_t> per_motor;
  for (const auto& f : frames_) {
    if (f.receive_mono_ns > from_mono_ns && f.receive_mono_ns <= to_mono_ns && f.kp > 0.0) ++per_motor[f.motor_id];
  }
  std::size_t most = 0;
  for (const auto& [motor, n] : per_motor) most = std::max(most, n);
  return most;
}

std::optional<FaultReply> BusWatch::first_fault_reply_after(int64_t t_mono_ns) const {
  const std::lock_guard lock(mutex_);
  for (const auto& f : faults_) {
    if (f.receive_mono_ns > t_mono_ns) return f;
  }
  return std::nullopt;
}

}  // namespace egomi::testing
