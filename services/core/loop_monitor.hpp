// Statistics of one periodic or event-driven loop for the health topic: achieved rate,
// latency percentiles over the last reporting window, overruns, and the time of the last
// iteration (a stalled loop stops the systemd watchdog pings).
//
// Threading: record() from the loop's own thread; snapshot() from the health thread.
// record() takes a short uncontended lock and never allocates (the window is preallocated).
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace egomi {

struct LoopSnapshot {
  std::string name;
  double rate_hz = 0.0;
  double target_rate_hz = 0.0;
  double latency_p50_ms = 0.0;
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
  uint64_t iterations = 0;
  uint64_t overruns = 0;
  int64_t last_iteration_mono_ns = 0;  // 0 before the first iteration
};

class LoopMonitor {
 public:
  // target_rate_hz 0 means event-driven (no overrun accounting). stall_s: an iteration gap
  // longer than this marks the loop stalled (0: never).
  LoopMonitor(std::string name, double target_rate_hz, double stall_s,
              std::size_t window_capacity = 4096);

  // One iteration finished now after doing `latency_s` of work (or end-to-end latency).
  void record(double latency_s);

  // Returns the statistics since the previous snapshot and starts a new window.
  LoopSnapshot snapshot();

  // True when the loop has run at least once and has not iterated for longer than stall_s,
  // or never ran although stall_s has passed since construction.
  bool stalled(int64_t now_mono_ns) const;

  const std::string& name() const { return name_; }

 private:
  const std::string name_;
  const double target_rate_hz_;
  const int64_t stall_ns_;
  const int64_t created_mono_ns_;
  mutable std::mutex mutex_;
  std::vector<double> window_s_;
  std::size_t window_count_ = 0;
  uint64_t iterations_ = 0;
  uint64_t overruns_ = 0;
  uint64_t window_iterations_ = 0;
  int64_t window_start_mono_ns_;
  int64_t last_mono_ns_ = 0;
};

}  // namespace egomi
