// EpisodeRecorder: the raw episode recorder as an in-process library (no DDS): the service
// egomi_recorder_svc, the scripted operator, tests and benchmarks all record through it.
// The folder layout it writes is docs/raw_episode.md.
//
//   EpisodeRecorder rec(options);
//   rec.start(meta);                          // creates <output_dir>/<episode>.partial/
//   rec.add_frame("head", frame);             // from camera threads
//   rec.add_vr(vr); rec.add_gripper(Side::kLeft, g); rec.add_ee(ee);
//   StopResult r = rec.stop();                // fsync, meta.json, rename to <episode>/
//
// Threading contract:
//  - start(), stop() and the destructor: from one controlling thread at a time (they
//    serialise on an internal lock). stop() detaches the episode under the lock and
//    finalises it outside, so producers are never held up by a finalisation.
//  - add_*(): from any threads, concurrently; they never wait for encoding or disk: a frame
//    is copied into the camera's bounded queue or dropped (counted), a stream line goes to a
//    user-space buffer under a short lock. They return false when nothing is recording, the
//    sample was dropped or rejected, or the episode failed.
//  - status(): any thread.
// Before start() and after stop() samples are ignored (add_* returns false). On a write
// failure (ENOSPC, EIO) the episode turns failed: status().state is kFailed with the error
// (path and errno text), samples are refused, nothing crashes; the controller then calls
// stop(), which keeps what was written under the `.partial` name. Earlier episodes are
// never touched.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <vector>

#include "capture_svc/recorder/episode.hpp"

namespace egomi::recorder {

using RecorderOptions = EpisodeOptions;

enum class RecorderState { kIdle, kRecording, kFailed };
const char* state_name(RecorderState s);

struct RecorderStatus {
  RecorderState state = RecorderState::kIdle;
  std::string episode;             // name of the running (or last) episode
  std::string path;                // its folder now
  int64_t start_stamp_ns = 0;
  std::vector<std::pair<std::string, CameraCounters>> cameras;
  StreamCounters streams;
  uint64_t bytes = 0;
  std::string error;               // the failure, empty when none
  uint64_t episodes_completed = 0; // by this recorder since construction
  uint64_t episodes_failed = 0;
};

struct StopResult {
  bool was_recording = false;
  bool complete = false;           // renamed to its complete name
  std::string episode;
  std::string path;                // final folder (complete) or the `.partial` one
  std::string error;
  RecorderStatus last;             // counters at the end of the episode
};

class EpisodeRecorder {
 public:
  explicit EpisodeRecorder(RecorderOptions options);
  // Stops (and finalises) a running episode.
  ~EpisodeRecorder();
  EpisodeRecorder(const EpisodeRecorder&) = delete;
  EpisodeRecorder& operator=(const EpisodeRecorder&) = delete;

  // Starts an episode stamped now (CLOCK_REALTIME); returns its `.partial` folder. Throws
  // RecorderError when one is already running or its files cannot be created (the error
  // names the path and errno).
  std::string start(const EpisodeMeta& meta);
  // Finalises the running episode; never throws. was_recording false when idle.
  StopResult stop();

  bool add_frame(std::string_view camera, const FrameView& frame);
  bool add_vr(const VrSample& s);
  bool add_gripper(Side side, const GripperSample& s);
  bool add_ee(const EeSample& s);

  RecorderStatus status() const;
  bool recording() const;
  // For producers that must not lose frames (the scripted operator, tests): waits until the
  // camera's encoder queue has room for one more frame; false after timeout_s.
  bool wait_for_queue_room(std::string_view camera, double timeout_s) const;
  const RecorderOptions& options() const { return options_; }

 private:
  RecorderStatus status_of(const Episode& e) const;

  const RecorderOptions options_;
  std::mutex control_;                 // start/stop
  mutable std::shared_mutex episode_mutex_;  // shared: add_*, status; exclusive: swap
  std::unique_ptr<Episode> episode_;
  std::string last_episode_;
  std::string last_path_;
  std::string last_error_;
  std::atomic<uint64_t> completed_{0};
  std::atomic<uint64_t> failed_{0};
};

}  // namespace egomi::recorder
