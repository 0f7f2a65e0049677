// Episode: one raw episode being written (docs/raw_episode.md): its `.partial` folder, a
// CameraRecorder per camera, the stream files, a flusher thread that bounds how long a
// line stays in user space, and the finalisation (fsync of every file and folder, meta.json,
// rename to the complete name). Owned and driven by EpisodeRecorder.
//
// Threading: add_*() from any thread, concurrently with each other (never with finish());
// status queries from any thread; finish() once. A failure on any thread (ENOSPC, EIO)
// marks the episode failed: later samples are refused, and finish() leaves the folder
// under its `.partial` name.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "capture_svc/recorder/camera_recorder.hpp"
#include "capture_svc/recorder/episode_meta.hpp"
#include "capture_svc/recorder/stream_writer.hpp"

namespace egomi::recorder {

struct EpisodeOptions {
  std::string output_dir;
  std::vector<CameraSpec> cameras;
  EncoderOptions encoder;
  std::size_t queue_frames = 8;
  double flush_period_s = 0.2;
  std::shared_ptr<SysIo> io;
};

struct StreamCounters {
  uint64_t vr_rows = 0;
  uint64_t gripper_left_rows = 0;
  uint64_t gripper_right_rows = 0;
  uint64_t ee_rows = 0;
};

class Episode {
 public:
  // Creates `<output_dir>/<name>.partial/` with its files and writes the first meta.json.
  // Throws RecorderError (with errno) when anything cannot be created.
  Episode(const EpisodeOptions& options, const EpisodeMeta& meta, int64_t start_stamp_ns, uint32_t seq);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  bool add_frame(std::string_view camera, const FrameView& frame);
  bool add_vr(const VrSample& s);
  bool add_gripper(Side side, const GripperSample& s);
  bool add_ee(const EeSample& s);

  // Stops every thread, closes and fsyncs every file, writes the final meta.json and, when
  // nothing failed, renames the folder to its complete name. Returns whether it is complete.
  bool finish(int64_t stop_stamp_ns);

  const std::string& name() const { return name_; }
  // The folder as it is now: `.partial` until finish() completed it.
  std::string path() const;
  int64_t start_stamp_ns() const { return start_stamp_ns_; }
  bool failed() const { return failed_.load(); }
  std::string error() const;
  std::vector<std::pair<std::string, CameraCounters>> camera_counters() const;
  StreamCounters stream_counters() const;
  uint64_t bytes() const;

 private:
  bool append(StreamWriter& w, const std::string_view line);
  void fail(const std::string& message);
  void flusher() noexcept;
  nlohmann::json meta_json(bool complete, int64_t stop_stamp_ns) const;

  const EpisodeOptions options_;
  const EpisodeMeta meta_;
  const int64_t start_stamp_ns_;
  const uint32_t seq_;
  const std::string name_;
  const std::string partial_path_;
  const std::string final_path_;
  const int64_t flush_period_ns_;
  std::shared_ptr<SysIo> io_;

  std::vector<std::unique_ptr<CameraRecorder>> cameras_;
  std::unique_ptr<StreamWriter> vr_;
  std::unique_ptr<StreamWriter> gripper_left_;
  std::unique_ptr<StreamWriter> gripper_right_;
  std::unique_ptr<StreamWriter> ee_;

  std::atomic<bool> failed_{false};
  std::atomic<bool> complete_{false};
  mutable std::mutex mutex_;
  std::string error_;
  bool stop_ = false;
  bool finished_ = false;
  std::condition_variable cv_;
  std::thread flusher_;
};

}  // namespace egomi::recorder
