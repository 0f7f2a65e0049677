// The minimum-RTT clock-offset filter: see clock_offset_estimator.hpp.
#include "capture_svc/vr/clock_offset_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace egomi::capture {

ClockOffsetEstimator::ClockOffsetEstimator(std::size_t window) : window_(std::max<std::size_t>(window, 1)) {}

bool ClockOffsetEstimator::add(int64_t t_host_sent_ns, double t_page_ms, int64_t t_host_received_ns) {
  if (!std::isfinite(t_page_ms) || t_host_received_ns < t_host_sent_ns) return false;
  const int64_t t_page_ns = std::llround(t_page_ms * 1e6);
  Sample s;
  s.rtt_ns = t_host_received_ns - t_host_sent_ns;
  // (t0 + t2) / 2 without overflow: t0 + rtt / 2.
  s.offset_ns = t_host_sent_ns + s.rtt_ns / 2 - t_page_ns;
  samples_.push_back(s);
  while (samples_.size() > window_) samples_.pop_front();
  return true;
}

ClockOffsetEstimator::Sample ClockOffsetEstimator::best() const {
  if (samples_.empty()) return Sample{};
  // Ties go to the newest exchange (the page clock may drift slowly).
  auto it = samples_.rbegin();
  for (auto i = samples_.rbegin(); i != samples_.rend(); ++i) {
    if (i->rtt_ns < it->rtt_ns) it = i;
  }
  return *it;
}

int64_t ClockOffsetEstimator::to_host_ns(double t_page_ms) const {
  return std::llround(t_page_ms * 1e6) + offset_ns();
}

}  // namespace egomi::capture
