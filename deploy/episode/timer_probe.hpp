// The host's own timer jitter during a run, the baseline the control jitter is judged against:
// a thread of the monitor that sleeps to absolute deadlines at the control period and records
// when it woke. It is scheduled like the monitor's DDS threads that time target/ee's
// arrivals, so what a loaded machine adds to those arrivals it adds here too, and what the
// stack adds (a stalled control loop, a slow hop) it does not.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace egomi::episode {

class TimerProbe {
 public:
  explicit TimerProbe(double period_s);
  ~TimerProbe();
  TimerProbe(const TimerProbe&) = delete;
  TimerProbe& operator=(const TimerProbe&) = delete;

  // CLOCK_MONOTONIC wake-up times so far (at most one hour's worth are kept).
  std::vector<int64_t> wakes() const;

 private:
  void run();
  int64_t period_ns_;
  mutable std::mutex mutex_;
  std::vector<int64_t> wakes_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace egomi::episode
