// CameraGrabber: frames reach the callback on the grab thread with seq +1, stamps that
// increase and are taken at capture on both clocks, frames paced no faster than the rate; open failures and a lost device
// are retried with backoff; exceptions from the source or the callback are counted and never
// leave the thread; refused frames are counted as dropped; a finite source ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "capture_svc/camera/camera_grabber.hpp"
#include "capture_svc/camera/simulated_camera.hpp"
#include "services/core/clock.hpp"
#include "tests/unit/capture_camera/test_sources.hpp"

namespace egomi::camera {
namespace {

using test_sources::ScriptedSource;

struct Seen {
  uint32_t seq;
  int64_t stamp_mono_ns;
  int64_t stamp_real_ns;
  int64_t callback_mono_ns;
  int64_t callback_real_ns;
};

bool wait_for(const std::function<bool()>& done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

uint64_t count_of(const ErrorCounters& errors, const std::string& reason) {
  for (const auto& [name, n] : errors.snapshot()) {
    if (name == reason) return n;
  }
  return 0;
}

TEST(CameraGrabber, StampsAreMonotonicAndCloseToCaptureTime) {
  SimulatedCameraOptions o;
  o.name = "head";
  o.width_px = 160;
  o.height_px = 90;
  o.fps = 50.0;
  std::mutex m;
  std::vector<Seen> seen;
  ErrorCounters errors;
  LoopMonitor loop("camera.head", 50.0, 1.0);
  CameraGrabber grabber(std::make_unique<SimulatedCamera>(o), {}, [&](const CameraFrame& f) {
    const std::lock_guard lock(m);
    seen.push_back({f.seq, f.stamp_mono_ns, f.stamp_realtime_ns, monotonic_ns(), realtime_ns()});
    return true;
  }, errors, &loop);
  const int64_t start_real_ns = realtime_ns();
  grabber.start();
  ASSERT_TRUE(wait_for([&] {
    const std::lock_guard lock(m);
    return seen.size() >= 25;
  }, 10.0));
  grabber.stop();
  EXPECT_EQ(grabber.state(), CameraGrabber::State::kStopped);
  const std::lock_guard lock(m);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const Seen& s = seen[i];
    EXPECT_EQ(s.seq, i);
    EXPECT_GE(s.stamp_real_ns, start_real_ns);
    // Stamped at capture, before rendering: no later than the callback, and this capture's
    // own time, taken after the previous frame was handed over (never a stale stamp). Each
    // is an order of events, so a loaded machine cannot break it; the 1 s is a sanity bound.
    EXPECT_LE(s.stamp_mono_ns, s.callback_mono_ns);
    EXPECT_LT(s.callback_mono_ns - s.stamp_mono_ns, 1'000'000'000);
    EXPECT_LE(s.stamp_real_ns, s.callback_real_ns);
    EXPECT_LT(s.callback_real_ns - s.stamp_real_ns, 1'000'000'000);
    if (i > 0) {
      EXPECT_GT(s.stamp_mono_ns, seen[i - 1].callback_mono_ns) << "frame " << i;
      EXPECT_GT(s.stamp_mono_ns, seen[i - 1].stamp_mono_ns);
      EXPECT_GT(s.stamp_real_ns, seen[i - 1].stamp_real_ns);
    }
  }
  // Paced at 50 fps: frames cannot come faster than one per 20 ms (the pacer's exact schedule,
  // its catch-up and its restart after a stall are checked on a stepped clock in
  // frame_pacer_test.cpp); a late machine only makes them slower, so the upper bound is a
  // sanity bound in seconds.
  const double span_s = ns_to_s(seen.back().stamp_mono_ns - seen.front().stamp_mono_ns);
  EXPECT_GE(span_s, 0.0199 * static_cast<double>(seen.size() - 1));
  EXPECT_LT(span_s, 5.0);
  const GrabberStats st = grabber.stats();
  EXPECT_EQ(st.frames, seen.size());
  EXPECT_EQ(st.dropped, 0U);
  EXPECT_EQ(count_of(errors, "head.stamp_not_monotonic"), 0U);
  EXPECT_GE(loop.snapshot().iterations, 25U);
}

TEST(CameraGrabber, RetriesAFailingOpenWithBackoff) {
  auto source = std::make_unique<ScriptedSource>();
  source->fail_opens = 3;
  ScriptedSource* raw = source.get();
  ErrorCounters errors;
  std::atomic<int> frames{0};
  GrabberOptions o;
  o.reconnect_min_s = 0.02;
  o.reconnect_max_s = 0.08;
  CameraGrabber grabber(std::move(source), o, [&](const CameraFrame&) {
    ++frames;
    return true;
  }, errors);
  const int64_t t0 = monotonic_ns();
  grabber.start();
  ASSERT_TRUE(wait_for([&] { return frames.load() > 0; }, 5.0));
  const double elapsed_s = ns_to_s(monotonic_ns() - t0);
  // Backoff 0.02 + 0.04 + 0.08 s before the fourth open.
  EXPECT_GE(elapsed_s, 0.13);
  EXPECT_EQ(raw->opens.load(), 4);
  EXPECT_EQ(grabber.stats().open_failures, 3U);
  EXPECT_EQ(count_of(errors, "scripted.open_failed"), 3U);
  EXPECT_EQ(grabber.last_error(), "");
  EXPECT_EQ(grabber.state(), CameraGrabber::State::kStreaming);
  grabber.stop();
}

TEST(CameraGrabber, StateAndErrorExplainAPendingOpen) {
  auto source = std::make_unique<ScriptedSource>();
  source->fail_opens = 1000;
  ErrorCounters errors;
  GrabberOptions o;
  o.reconnect_min_s = 0.01;
  o.reconnect_max_s = 0.02;
  CameraGrabber grabber(std::move(source), o, [](const CameraFrame&) { return true; }, errors);
  grabber.start();
  ASSERT_TRUE(wait_for([&] { return grabber.stats().open_failures >= 2; }, 5.0));
  EXPECT_EQ(grabber.state(), CameraGrabber::State::kOpening);
  EXPECT_NE(grabber.last_error().find("scripted open failure"), std::string::npos);
  const auto t0 = std::chrono::steady_clock::now();
  grabber.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(500)) << "stop waits out no backoff";
}

TEST(CameraGrabber, ReconnectsALostDeviceAndKeepsSeqCounting) {
  auto source = std::make_unique<ScriptedSource>();
  source->lost_after_frames = 5;
  ScriptedSource* raw = source.get();
  ErrorCounters errors;
  std::mutex m;
  std::vector<uint32_t> seqs;
  GrabberOptions o;
  o.reconnect_min_s = 0.01;
  CameraGrabber grabber(std::move(source), o, [&](const CameraFrame& f) {
    const std::lock_guard lock(m);
    seqs.push_back(f.seq);
    return true;
  }, errors);
  grabber.start();
  ASSERT_TRUE(wait_for([&] {
    const std::lock_guard lock(m);
    return seqs.size() >= 10;
  }, 5.0));
  grabber.stop();
  EXPECT_EQ(raw->opens.load(), 2);
  EXPECT_EQ(grabber.stats().lost, 1U);
  EXPECT_EQ(grabber.stats().reconnects, 1U);
  EXPECT_EQ(count_of(errors, "scripted.lost"), 1U);
  const std::lock_guard lock(m);
  for (std::size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], i);
}

TEST(CameraGrabber, ExceptionsNeverLeaveTheThread) {
  auto source = std::make_unique<ScriptedSource>();
  source->throw_on_grab = 3;
  ErrorCounters errors;
  std::atomic<int> calls{0};
  GrabberOptions o;
  o.reconnect_min_s = 0.01;
  CameraGrabber grabber(std::move(source), o, [&](const CameraFrame&) -> bool {
    if (++calls == 2) throw std::runtime_error("publisher bug");
    return true;
  }, errors);
  grabber.start();
  ASSERT_TRUE(wait_for([&] { return calls.load() >= 10; }, 5.0));
  grabber.stop();
  const GrabberStats st = grabber.stats();
  EXPECT_EQ(st.exceptions, 2U);  // one from grab(), one from the callback
  EXPECT_EQ(st.lost, 1U);         // the source's exception is handled as a lost device
  EXPECT_EQ(st.dropped, 1U);      // the callback's frame did not go out
  EXPECT_EQ(count_of(errors, "scripted.exception"), 2U);
}

TEST(CameraGrabber, CountsRefusedFramesAsDroppedAndRetriesAsFailedGrabs) {
  auto source = std::make_unique<ScriptedSource>();
  source->retry_every = 4;
  source->period = std::chrono::milliseconds(1);
  ErrorCounters errors;
  std::atomic<int> calls{0};
  CameraGrabber grabber(std::move(source), {}, [&](const CameraFrame&) { return ++calls % 2 == 0; }, errors);
  grabber.start();
  ASSERT_TRUE(wait_for([&] { return calls.load() >= 20; }, 5.0));
  grabber.stop();
  const GrabberStats st = grabber.stats();
  EXPECT_GE(st.dropped, 10U);
  EXPECT_GE(st.frames, 10U);
  EXPECT_GE(st.failed_grabs, 5U);
  EXPECT_EQ(count_of(errors, "scripted.dropped"), st.dropped);
  EXPECT_EQ(count_of(errors, "scripted.grab_failed"), st.failed_grabs);
}

}  // namespace
}  // namespace egomi::camera
