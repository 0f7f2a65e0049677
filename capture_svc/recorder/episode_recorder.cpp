// EpisodeRecorder: lifecycle and locking around Episode.
#include "capture_svc/recorder/episode_recorder.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "capture_svc/recorder/episode_files.hpp"
#include "capture_svc/recorder/recorder_error.hpp"
#include "services/core/clock.hpp"

namespace egomi::recorder {

const char* state_name(RecorderState s) {
  switch (s) {
    case RecorderState::kIdle: return "idle";
    case RecorderState::kRecording: return "recording";
    case RecorderState::kFailed: return "failed";
  }
  return "unknown";
}

EpisodeRecorder::EpisodeRecorder(RecorderOptions options) : options_(std::move(options)) {
  for (std::size_t i = 0; i < options_.cameras.size(); ++i) {
    const std::string& n = options_.cameras[i].name;
    const bool valid = !n.empty() && n.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
    if (!valid) throw RecorderError("camera name '" + n + "' must be non-empty [a-z0-9_]");
    for (std::size_t j = 0; j < i; ++j) {
      if (options_.cameras[j].name == n) throw RecorderError("camera name '" + n + "' given twice");
    }
  }
  if (options_.output_dir.empty()) throw RecorderError("recorder: output_dir is empty");
}

EpisodeRecorder::~EpisodeRecorder() { stop(); }

std::string EpisodeRecorder::start(const EpisodeMeta& meta) {
  std::lock_guard control(control_);
  {
    std::shared_lock lock(episode_mutex_);
    if (episode_) throw RecorderError("recorder: episode " + episode_->name() + " is already recording");
  }
  const uint32_t seq = next_episode_seq(options_.output_dir);
  auto episode = std::make_unique<Episode>(options_, meta, realtime_ns(), seq);
  const std::string path = episode->path();
  spdlog::info("recorder: started {}", path);
  std::unique_lock lock(episode_mutex_);
  episode_ = std::move(episode);
  last_episode_ = episode_->name();
  last_path_ = path;
  last_error_.clear();
  return path;
}

StopResult EpisodeRecorder::stop() {
  std::lock_guard control(control_);
  std::unique_ptr<Episode> episode;
  {
    std::unique_lock lock(episode_mutex_);
    episode = std::move(episode_);
  }
  StopResult r;
  if (!episode) return r;
  r.was_recording = true;
  r.episode = episode->name();
  r.complete = episode->finish(realtime_ns());
  r.path = episode->path();
  r.error = episode->error();
  r.last = status_of(*episode);
  r.last.state = RecorderState::kIdle;
  (r.complete ? completed_ : failed_).fetch_add(1);
  if (r.complete) {
    spdlog::info("recorder: completed {}", r.path);
  } else {
    spdlog::error("recorder: episode {} left incomplete at {}: {}", r.episode, r.path, r.error);
  }
  std::unique_lock lock(episode_mutex_);
  last_path_ = r.path;
  last_error_ = r.error;
  return r;
}

bool EpisodeRecorder::add_frame(std::string_view camera, const FrameView& frame) {
  std::shared_lock lock(episode_mutex_);
  return episode_ && episode_->add_frame(camera, frame);
}

bool EpisodeRecorder::add_vr(const VrSample& s) {
  std::shared_lock lock(episode_mutex_);
  return episode_ && episode_->add_vr(s);
}

bool EpisodeRecorder::add_gripper(Side side, const GripperSample& s) {
  std::shared_lock lock(episode_mutex_);
  return episode_ && episode_->add_gripper(side, s);
}

bool EpisodeRecorder::add_ee(const EeSample& s) {
  std::shared_lock lock(episode_mutex_);
  return episode_ && episode_->add_ee(s);
}

RecorderStatus EpisodeRecorder::status_of(const Episode& e) const {
  RecorderStatus s;
  s.state = e.failed() ? RecorderState::kFailed : RecorderState::kRecording;
  s.episode = e.name();
  s.path = e.path();
  s.start_stamp_ns = e.start_stamp_ns();
  s.cameras = e.camera_counters();
  s.streams = e.stream_counters();
  s.bytes = e.bytes();
  s.error = e.error();
  s.episodes_completed = completed_.load();
  s.episodes_failed = failed_.load();
  return s;
}

bool EpisodeRecorder::wait_for_queue_room(std::string_view camera, double timeout_s) const {
  const int64_t give_up_ns = monotonic_ns() + s_to_ns(timeout_s);
  do {
    for (const auto& [name, c] : status().cameras) {
      if (name == camera && c.received - c.encoded - c.dropped - c.rejected + 1 < options_.queue_frames) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  } while (monotonic_ns() < give_up_ns);
  return false;
}

RecorderStatus EpisodeRecorder::status() const {
  std::shared_lock lock(episode_mutex_);
  if (episode_) return status_of(*episode_);
  RecorderStatus s;
  s.episode = last_episode_;
  s.path = last_path_;
  s.error = last_error_;
  s.episodes_completed = completed_.load();
  s.episodes_failed = failed_.load();
  return s;
}

bool EpisodeRecorder::recording() const {
  std::shared_lock lock(episode_mutex_);
  return episode_ != nullptr;
}

}  // namespace egomi::recorder
