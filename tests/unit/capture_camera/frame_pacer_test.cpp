// FramePacer on a stepped clock: frame k is due exactly k periods after the first, a caller
// that is late by less than a period gets the missed due time at once (the schedule is kept,
// no frame dropped), and one late by more restarts the schedule at its own time instead of
// bursting frames to catch up, counting the frames given up. No wall-clock time is involved.
#include <gtest/gtest.h>

#include <vector>

#include "capture_svc/camera/frame_pacer.hpp"

namespace egomi::camera {
namespace {

// A clock that only moves when the pacer sleeps (to the time it asks for) or the test says so.
struct SteppedClock {
  int64_t now_ns = 1'000'000'000;
  std::vector<int64_t> sleeps_until_ns;
  PacerClock clock() {
    return {[this] { return now_ns; }, [this](int64_t t_ns) {
              sleeps_until_ns.push_back(t_ns);
              if (t_ns > now_ns) now_ns = t_ns;
            }};
  }
};

TEST(FramePacer, FramesAreDueOnePeriodApartFromTheFirst) {
  SteppedClock c;
  FramePacer pacer(50.0, c.clock());
  ASSERT_EQ(pacer.period_ns(), 20'000'000);
  const int64_t start_ns = c.now_ns;
  EXPECT_EQ(pacer.wait(), start_ns);  // the first frame at once
  for (int64_t k = 1; k <= 100; ++k) {
    c.now_ns += 3'000'000;  // the caller's work between frames, well under a period
    EXPECT_EQ(pacer.wait(), start_ns + k * 20'000'000) << "frame " << k;
    EXPECT_EQ(c.now_ns, start_ns + k * 20'000'000) << "slept to the due time";
  }
  EXPECT_EQ(c.sleeps_until_ns.size(), 100U);
  EXPECT_EQ(pacer.skipped(), 0U);
}

TEST(FramePacer, ALateCallerWithinAPeriodKeepsTheSchedule) {
  SteppedClock c;
  FramePacer pacer(50.0, c.clock());
  const int64_t start_ns = pacer.wait();
  c.now_ns += 35'000'000;  // frame 1 was due at +20 ms: late by 15 ms
  EXPECT_EQ(pacer.wait(), start_ns + 20'000'000);
  EXPECT_TRUE(c.sleeps_until_ns.empty()) << "a due time already past is returned without sleeping";
  EXPECT_EQ(pacer.wait(), start_ns + 40'000'000);  // back on the schedule
  EXPECT_EQ(c.now_ns, start_ns + 40'000'000);
  EXPECT_EQ(pacer.skipped(), 0U);
}

TEST(FramePacer, AStallLongerThanAPeriodRestartsTheScheduleWithoutABurst) {
  SteppedClock c;
  FramePacer pacer(50.0, c.clock());
  const int64_t start_ns = pacer.wait();
  EXPECT_EQ(pacer.wait(), start_ns + 20'000'000);
  c.now_ns += 110'000'000;  // stalled: frame 2 was due at +40 ms, now is +130 ms
  const int64_t restart_ns = c.now_ns;
  EXPECT_EQ(pacer.wait(), restart_ns) << "the frame after a stall is now, not a missed due time";
  EXPECT_EQ(pacer.skipped(), 4U);  // frames 2..5 (due +40, +60, +80, +100 ms) given up
  // Every later frame is one period after the previous one: no catching up.
  int64_t previous_ns = restart_ns;
  for (int k = 0; k < 10; ++k) {
    const int64_t due_ns = pacer.wait();
    EXPECT_EQ(due_ns - previous_ns, 20'000'000) << "frame " << k << " after the restart";
    previous_ns = due_ns;
  }
}

TEST(FramePacer, RestartBeginsANewScheduleAtTheNextWait) {
  SteppedClock c;
  FramePacer pacer(25.0, c.clock());
  pacer.wait();
  pacer.wait();
  c.now_ns += 1'000'000'000;
  pacer.restart();
  const int64_t t_ns = c.now_ns;
  EXPECT_EQ(pacer.wait(), t_ns);
  EXPECT_EQ(pacer.wait(), t_ns + 40'000'000);
  EXPECT_EQ(pacer.skipped(), 0U) << "a restart is not a stall";
}

}  // namespace
}  // namespace egomi::camera
