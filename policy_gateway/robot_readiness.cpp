// RobotReadiness: see robot_readiness.hpp.
#include "policy_gateway/robot_readiness.hpp"

#include <algorithm>
#include <cmath>

namespace egomi::gateway {

RobotReadiness::RobotReadiness(std::vector<std::string> services, double health_timeout_s)
    : services_(std::move(services)), timeout_ns_(std::llround(health_timeout_s * 1e9)) {
  for (const std::string& s : services_) last_[s] = Last{};
}

void RobotReadiness::update(const std::string& service, bool active, int64_t receive_mono_ns) {
  const std::lock_guard lock(mutex_);
  const auto it = last_.find(service);
  if (it == last_.end()) return;
  it->second = Last{active, receive_mono_ns, true};
}

bool RobotReadiness::ready_locked(const Last& last, int64_t now_mono_ns) const {
  return last.seen && last.active && now_mono_ns - last.receive_mono_ns <= timeout_ns_;
}

bool RobotReadiness::ready(int64_t now_mono_ns) const {
  const std::lock_guard lock(mutex_);
  return std::all_of(last_.begin(), last_.end(),
                     [&](const auto& kv) { return ready_locked(kv.second, now_mono_ns); });
}

std::string RobotReadiness::waiting_for(int64_t now_mono_ns) const {
  const std::lock_guard lock(mutex_);
  std::string out;
  for (const std::string& s : services_) {
    if (ready_locked(last_.at(s), now_mono_ns)) continue;
    out += (out.empty() ? "" : ", ") + s;
  }
  return out;
}

}  // namespace egomi::gateway
