// Implementation of LoopMonitor.
#include "services/core/loop_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "services/core/clock.hpp"

namespace egomi {

LoopMonitor::LoopMonitor(std::string name, double target_rate_hz, double stall_s,
                         std::size_t window_capacity)
    : name_(std::move(name)),
      target_rate_hz_(target_rate_hz),
      stall_ns_(s_to_ns(stall_s)),
      created_mono_ns_(monotonic_ns()),
      window_s_(std::max<std::size_t>(window_capacity, 1)),
      window_start_mono_ns_(created_mono_ns_) {}

void LoopMonitor::record(double latency_s) {
  const int64_t now = monotonic_ns();
  std::lock_guard lock(mutex_);
  if (target_rate_hz_ > 0.0 && last_mono_ns_ != 0) {
    const double period_s = ns_to_s(now - last_mono_ns_);
    if (period_s > 1.5 / target_rate_hz_) ++overruns_;
  }
  // Keep the newest samples when the window overflows (a ring over the last N).
  window_s_[window_count_ % window_s_.size()] = latency_s;
  ++window_count_;
  ++iterations_;
  ++window_iterations_;
  last_mono_ns_ = now;
}

LoopSnapshot LoopMonitor::snapshot() {
  const int64_t now = monotonic_ns();
  LoopSnapshot s;
  std::vector<double> samples;
  {
    std::lock_guard lock(mutex_);
    const std::size_t n = std::min(window_count_, window_s_.size());
    samples.assign(window_s_.begin(), window_s_.begin() + static_cast<std::ptrdiff_t>(n));
    const double elapsed_s = ns_to_s(now - window_start_mono_ns_);
    s.rate_hz = elapsed_s > 0.0 ? static_cast<double>(window_iterations_) / elapsed_s : 0.0;
    s.iterations = iterations_;
    s.overruns = overruns_;
    s.last_iteration_mono_ns = last_mono_ns_;
    window_count_ = 0;
    window_iterations_ = 0;
    window_start_mono_ns_ = now;
  }
  s.name = name_;
  s.target_rate_hz = target_rate_hz_;
  if (!samples.empty()) {
    std::sort(samples.begin(), samples.end());
    // Nearest-rank percentile: the smallest sample with at least q of the window <= it.
    auto at = [&](double q) {
      const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(samples.size())));
      return samples[std::clamp<std::size_t>(rank, 1, samples.size()) - 1] * 1e3;
    };
    s.latency_p50_ms = at(0.5);
    s.latency_p99_ms = at(0.99);
    s.latency_max_ms = samples.back() * 1e3;
  }
  return s;
}

bool LoopMonitor::stalled(int64_t now_mono_ns) const {
  if (stall_ns_ <= 0) return false;
  std::lock_guard lock(mutex_);
  const int64_t since = last_mono_ns_ != 0 ? last_mono_ns_ : created_mono_ns_;
  return now_mono_ns - since > stall_ns_;
}

}  // namespace egomi
