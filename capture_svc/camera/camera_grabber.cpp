// CameraGrabber: see camera_grabber.hpp.
#include "capture_svc/camera/camera_grabber.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <exception>

#include "services/core/clock.hpp"

namespace egomi::camera {

namespace {

constexpr int64_t kPlausibleCaptureAgeNs = 1'000'000'000;  // a buffer time older than 1 s is not trusted
constexpr auto kRetryPause = std::chrono::milliseconds(5);  // after a grab without a frame

}  // namespace

CameraGrabber::CameraGrabber(std::unique_ptr<CameraSource> source, GrabberOptions options,
                             FrameCallback on_frame, ErrorCounters& errors, LoopMonitor* loop)
    : source_(std::move(source)),
      name_(source_->name()),
      options_(options),
      on_frame_(std::move(on_frame)),
      loop_(loop),
      c_dropped_(errors.counter(name_ + ".dropped")),
      c_failed_(errors.counter(name_ + ".grab_failed")),
      c_open_failed_(errors.counter(name_ + ".open_failed")),
      c_lost_(errors.counter(name_ + ".lost")),
      c_exception_(errors.counter(name_ + ".exception")),
      c_stamp_(errors.counter(name_ + ".stamp_not_monotonic")) {}

CameraGrabber::~CameraGrabber() { stop(); }

void CameraGrabber::start() {
  if (thread_.joinable()) return;
  {
    const std::lock_guard lock(mutex_);
    stop_ = false;
  }
  state_ = State::kOpening;
  thread_ = std::thread([this] { run(); });
}

void CameraGrabber::stop() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

GrabStatus CameraGrabber::capture(CameraSource& source, uint32_t seq, CameraFrame& frame) {
  GrabStatus s = source.grab();
  if (s != GrabStatus::kFrame) return s;
  int64_t mono_ns = monotonic_ns();
  int64_t real_ns = realtime_ns();
  const std::optional<int64_t> buffer_mono_ns = source.capture_mono_ns();
  if (buffer_mono_ns && *buffer_mono_ns <= mono_ns && mono_ns - *buffer_mono_ns < kPlausibleCaptureAgeNs) {
    real_ns -= mono_ns - *buffer_mono_ns;
    mono_ns = *buffer_mono_ns;
  }
  s = source.retrieve(frame.image);
  if (s != GrabStatus::kFrame) return s;
  frame.format = source.format();
  frame.stamp_mono_ns = mono_ns;
  frame.stamp_realtime_ns = real_ns;
  frame.seq = seq;
  return GrabStatus::kFrame;
}

const char* CameraGrabber::state_name(State state) {
  switch (state) {
    case State::kStopped: return "stopped";
    case State::kOpening: return "opening";
    case State::kStreaming: return "streaming";
    case State::kReconnecting: return "reconnecting";
    case State::kEnded: return "ended";
  }
  return "unknown";
}

GrabberStats CameraGrabber::stats() const {
  GrabberStats s;
  s.frames = frames_.load();
  s.dropped = dropped_.load();
  s.failed_grabs = failed_.load();
  s.open_failures = open_failures_.load();
  s.lost = lost_.load();
  s.reconnects = reconnects_.load();
  s.exceptions = exceptions_.load();
  return s;
}

std::string CameraGrabber::last_error() const {
  const std::lock_guard lock(mutex_);
  return last_error_;
}

void CameraGrabber::set_error(const std::string& text) {
  const std::lock_guard lock(mutex_);
  last_error_ = text;
}

bool CameraGrabber::wait_backoff(double delay_s) {
  std::unique_lock lock(mutex_);
  return !cv_.wait_for(lock, std::chrono::duration<double>(delay_s), [this] { return stop_; });
}

void CameraGrabber::run() {
  double backoff_s = options_.reconnect_min_s;
  bool first_open = true;
  bool ended = false;
  const auto stop_requested = [this] {
    const std::lock_guard lock(mutex_);
    return stop_;
  };
  while (!stop_requested()) {
    state_ = first_open ? State::kOpening : State::kReconnecting;
    OpenResult opened;
    try {
      opened = source_->open();
    } catch (const std::exception& e) {
      exceptions_.fetch_add(1);
      c_exception_.increment();
      opened = OpenResult::failure("camera '" + name_ + "': open threw: " + e.what());
    }
    if (!opened.ok()) {
      if (open_failures_.fetch_add(1) == 0 || last_error() != opened.error) {
        spdlog::error("{}; retrying every {}..{} s", opened.error, options_.reconnect_min_s,
                      options_.reconnect_max_s);
      }
      c_open_failed_.increment();
      set_error(opened.error);
      if (!wait_backoff(backoff_s)) break;
      backoff_s = std::min(2.0 * backoff_s, options_.reconnect_max_s);
      continue;
    }
    if (!first_open) {
      reconnects_.fetch_add(1);
      spdlog::info("camera '{}': reconnected", name_);
    }
    first_open = false;
    set_error("");
    state_ = State::kStreaming;
    const uint64_t frames_before = frames_.load() + dropped_.load();
    const bool reconnect = stream();
    if (frames_.load() + dropped_.load() > frames_before) backoff_s = options_.reconnect_min_s;
    try {
      source_->close();
    } catch (const std::exception& e) {
      exceptions_.fetch_add(1);
      c_exception_.increment();
      spdlog::error("camera '{}': close threw: {}", name_, e.what());
    }
    if (!reconnect) {
      ended = !stop_requested();
      break;
    }
    if (!wait_backoff(backoff_s)) break;
    backoff_s = std::min(2.0 * backoff_s, options_.reconnect_max_s);
  }
  state_ = ended ? State::kEnded : State::kStopped;
}

bool CameraGrabber::stream() {
  CameraFrame frame;
  const auto stop_requested = [this] {
    const std::lock_guard lock(mutex_);
    return stop_;
  };
  while (!stop_requested()) {
    GrabStatus s = GrabStatus::kRetry;
    try {
      s = capture(*source_, seq_, frame);
    } catch (const std::exception& e) {
      exceptions_.fetch_add(1);
      c_exception_.increment();
      lost_.fetch_add(1);
      c_lost_.increment();
      const std::string text = "camera '" + name_ + "': capture threw: " + e.what();
      spdlog::error("{}", text);
      set_error(text);
      return true;
    }
    switch (s) {
      case GrabStatus::kFrame: {
        ++seq_;
        if (frame.stamp_mono_ns <= last_stamp_mono_ns_) c_stamp_.increment();
        last_stamp_mono_ns_ = frame.stamp_mono_ns;
        bool published = false;
        try {
          published = on_frame_(frame);
        } catch (const std::exception& e) {
          exceptions_.fetch_add(1);
          c_exception_.increment();
          spdlog::error("camera '{}': publish callback threw: {}", name_, e.what());
        }
        if (published) {
          frames_.fetch_add(1);
        } else {
          dropped_.fetch_add(1);
          c_dropped_.increment();
        }
        if (loop_ != nullptr) loop_->record(ns_to_s(monotonic_ns() - frame.stamp_mono_ns));
        break;
      }
      case GrabStatus::kRetry:
        failed_.fetch_add(1);
        c_failed_.increment();
        std::this_thread::sleep_for(kRetryPause);
        break;
      case GrabStatus::kLost: {
        lost_.fetch_add(1);
        c_lost_.increment();
        const std::string text = "camera '" + name_ + "': device lost";
        spdlog::warn("{}; reconnecting", text);
        set_error(text);
        return true;
      }
      case GrabStatus::kEnd:
        spdlog::info("camera '{}': source ended after {} frames", name_, seq_);
        return false;
    }
  }
  return false;
}

}  // namespace egomi::camera
