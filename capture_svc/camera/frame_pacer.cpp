// FramePacer: see frame_pacer.hpp.
#include "capture_svc/camera/frame_pacer.hpp"

#include <cmath>
#include <utility>

#include "services/core/clock.hpp"

namespace egomi::camera {

PacerClock PacerClock::monotonic() {
  return {[] { return monotonic_ns(); }, [](int64_t t_ns) { sleep_until_monotonic_ns(t_ns); }};
}

FramePacer::FramePacer(double fps, PacerClock clock)
    : fps_(fps), period_ns_(static_cast<int64_t>(std::llround(1e9 / fps))), clock_(std::move(clock)) {}

int64_t FramePacer::wait() {
  const int64_t now_ns = clock_.now_ns();
  if (!started_) {
    started_ = true;
    start_ns_ = now_ns;
    index_ = 0;
    return now_ns;
  }
  ++index_;
  int64_t due_ns = start_ns_ + index_ * period_ns_;
  if (now_ns > due_ns + period_ns_) {
    skipped_ += static_cast<uint64_t>((now_ns - due_ns) / period_ns_);
    start_ns_ = now_ns;
    index_ = 0;
    return now_ns;
  }
  if (due_ns > now_ns) clock_.sleep_until_ns(due_ns);
  return due_ns;
}

}  // namespace egomi::camera
