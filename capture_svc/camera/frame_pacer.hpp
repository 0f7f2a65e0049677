// FramePacer: the frame clock of sources that have no hardware to pace them (the simulated
// camera, a file played back): frame k is due at start + k / fps on CLOCK_MONOTONIC.
//
// wait() sleeps until the next frame is due and returns that due time. A caller that falls
// more than one period behind (a stalled machine) restarts the schedule at now instead of
// bursting frames to catch up; skipped() counts the frames given up that way.
//
// Threading: one thread (the camera's grab thread).
#pragma once

#include <cstdint>
#include <functional>

namespace egomi::camera {

// The pacer's time: CLOCK_MONOTONIC and a real sleep by default; tests step a clock of their
// own (sleep_until then moves it to the due time).
struct PacerClock {
  std::function<int64_t()> now_ns;
  std::function<void(int64_t)> sleep_until_ns;
  static PacerClock monotonic();
};

class FramePacer {
 public:
  explicit FramePacer(double fps, PacerClock clock = PacerClock::monotonic());

  // Sleeps until the next due time; returns it (CLOCK_MONOTONIC ns).
  int64_t wait();
  // The next wait() starts a new schedule at its own call time (after open(), a loop).
  void restart() { started_ = false; }

  double fps() const { return fps_; }
  int64_t period_ns() const { return period_ns_; }
  uint64_t skipped() const { return skipped_; }

 private:
  double fps_;
  int64_t period_ns_;
  PacerClock clock_;
  bool started_ = false;
  int64_t start_ns_ = 0;
  int64_t index_ = 0;
  uint64_t skipped_ = 0;
};

}  // namespace egomi::camera
