// BusWatch: see bus_watch.hpp.
#include "tests/integration/deploy_faults/bus_watch.hpp"

#include <map>

#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"
#include "services/dm/dm_protocol.hpp"

namespace egomi::testing {

namespace {
constexpr std::size_t kMaxFrames = 2'000'000;
}

BusWatch::BusWatch(const std::string& bus_url, std::set<uint32_t> motor_ids)
    : url_(bus_url), ids_(std::move(motor_ids)), bus_(can::open_bus(bus_url)) {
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
    if (f.error || f.remote || f.extended || f.len != 8 || ids_.count(f.id) == 0) continue;
    const std::span<const uint8_t, 8> data(f.data.data(), 8);
    if (can::dm::decode_special(data)) continue;  // enable, disable, clear error
    const can::dm::MitCommand c = can::dm::decode_mit(data, limits);
    const std::lock_guard lock(mutex_);
    if (frames_.size() < kMaxFrames) frames_.push_back({monotonic_ns(), f.id, c.kp_Nm_per_rad});
  }
}

std::optional<int64_t> BusWatch::all_damped_after(int64_t t_mono_ns) const {
  const std::lock_guard lock(mutex_);
  std::map<uint32_t, int64_t> first;
  for (const auto& f : frames_) {
    if (f.receive_mono_ns <= t_mono_ns || f.kp != 0.0 || first.count(f.motor_id) != 0) continue;
    first[f.motor_id] = f.receive_mono_ns;
    if (first.size() == ids_.size()) return f.receive_mono_ns;
  }
  return std::nullopt;
}

std::size_t BusWatch::controlled_after(int64_t t_mono_ns) const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& f : frames_) n += f.receive_mono_ns > t_mono_ns && f.kp > 0.0 ? 1 : 0;
  return n;
}

}  // namespace egomi::testing
