// CameraGrabber: one thread per camera. It opens the source, grabs frame after frame, stamps
// each one at capture (CLOCK_REALTIME for the topic's stamp_ns, CLOCK_MONOTONIC for checks;
// moved back to the V4L2 buffer time when the source reports a plausible one), converts it
// and hands it to the publish callback on the same thread.
//
// Faults: a source that does not open, or reports kLost, is closed and reopened with
// exponential backoff (reconnect_min_s, doubling up to reconnect_max_s; reset by a frame).
// A kRetry grab counts as failed; a frame the callback refuses (returns false) as dropped; a
// file source's kEnd ends the thread's work (state kEnded). Exceptions (OpenCV backends can
// throw cv::Exception) are caught, counted and treated as a lost device: nothing leaves the
// thread. Counters go to `errors` under "<camera>.<reason>" and to stats().
//
// Before the first frame: nothing is called back; state() says kOpening or kReconnecting and
// last_error() why.
//
// Threading: start()/stop() from the owning thread; state(), stats(), last_error() from any
// thread. The callback runs on the grab thread and may block it (it is the publisher).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "capture_svc/camera/camera_frame.hpp"
#include "capture_svc/camera/camera_source.hpp"
#include "services/core/error_counters.hpp"
#include "services/core/loop_monitor.hpp"

namespace egomi::camera {

struct GrabberOptions {
  double reconnect_min_s = 0.2;
  double reconnect_max_s = 5.0;
};

struct GrabberStats {
  uint64_t frames = 0;          // frames handed to the callback
  uint64_t dropped = 0;         // frames the callback refused
  uint64_t failed_grabs = 0;    // grab or retrieve without a frame (kRetry)
  uint64_t open_failures = 0;
  uint64_t lost = 0;            // kLost or an exception while streaming
  uint64_t reconnects = 0;      // successful opens after the first
  uint64_t exceptions = 0;
};

class CameraGrabber {
 public:
  enum class State { kStopped, kOpening, kStreaming, kReconnecting, kEnded };
  // Receives each frame on the grab thread; returns false when it could not publish it.
  using FrameCallback = std::function<bool(const CameraFrame&)>;

  // `loop` (optional) records one iteration per frame for the health topic.
  CameraGrabber(std::unique_ptr<CameraSource> source, GrabberOptions options, FrameCallback on_frame,
                ErrorCounters& errors, LoopMonitor* loop = nullptr);
  ~CameraGrabber();
  CameraGrabber(const CameraGrabber&) = delete;
  CameraGrabber& operator=(const CameraGrabber&) = delete;

  void start();
  // Asks the thread to stop and joins it (at most one grab or backoff step later).
  void stop();

  // One capture on `source`: grab, stamp, retrieve. `frame` is filled (with `seq`) only when
  // kFrame is returned. Used by the thread; public for tests and one-shot tools.
  static GrabStatus capture(CameraSource& source, uint32_t seq, CameraFrame& frame);

  State state() const { return state_.load(); }
  static const char* state_name(State state);
  GrabberStats stats() const;
  std::string last_error() const;
  const std::string& name() const { return name_; }
  CameraSource& source() { return *source_; }

 private:
  void run();
  bool stream();            // false: stop requested or ended; true: reconnect
  bool wait_backoff(double delay_s);  // false if stop was requested meanwhile
  void set_error(const std::string& text);

  std::unique_ptr<CameraSource> source_;
  const std::string name_;
  GrabberOptions options_;
  FrameCallback on_frame_;
  LoopMonitor* loop_;

  ErrorCounters::Counter& c_dropped_;
  ErrorCounters::Counter& c_failed_;
  ErrorCounters::Counter& c_open_failed_;
  ErrorCounters::Counter& c_lost_;
  ErrorCounters::Counter& c_exception_;
  ErrorCounters::Counter& c_stamp_;

  std::atomic<State> state_{State::kStopped};
  std::atomic<uint64_t> frames_{0}, dropped_{0}, failed_{0}, open_failures_{0}, lost_{0}, reconnects_{0},
      exceptions_{0};
  mutable std::mutex mutex_;  // guards last_error_, stop_
  std::condition_variable cv_;
  std::string last_error_;
  bool stop_ = false;
  std::thread thread_;
  uint32_t seq_ = 0;
  int64_t last_stamp_mono_ns_ = 0;
};

}  // namespace egomi::camera
