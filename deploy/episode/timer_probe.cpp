// TimerProbe: see timer_probe.hpp.
#include "deploy/episode/timer_probe.hpp"

#include "services/core/clock.hpp"

namespace egomi::episode {

TimerProbe::TimerProbe(double period_s) : period_ns_(s_to_ns(period_s)) {
  thread_ = std::thread([this] { run(); });
}

TimerProbe::~TimerProbe() {
  stop_ = true;
  thread_.join();
}

std::vector<int64_t> TimerProbe::wakes() const {
  const std::lock_guard lock(mutex_);
  return wakes_;
}

void TimerProbe::run() {
  const std::size_t max_wakes = static_cast<std::size_t>(3600e9 / static_cast<double>(period_ns_)) + 1;
  int64_t next_ns = monotonic_ns() + period_ns_;
  while (!stop_) {
    sleep_until_monotonic_ns(next_ns);
    const int64_t now_ns = monotonic_ns();
    {
      const std::lock_guard lock(mutex_);
      if (wakes_.size() < max_wakes) wakes_.push_back(now_ns);
    }
    next_ns += period_ns_;
    if (next_ns < now_ns) next_ns = now_ns + period_ns_;  // late by more than a period: no catch-up burst
  }
}

}  // namespace egomi::episode
