// CameraRecorder: one camera of a running episode: a bounded queue of frames, an encoder
// thread that converts and encodes them into cameras/<name>.mp4, and the frame stamps in
// cameras/<name>.frames.csv (one line per encoded frame, in decode order).
//
// push() never blocks on encoding: it copies the frame into a free slot of the queue, or
// drops it and counts it when all queue_frames slots are taken. The size is fixed by the
// spec, or by the first frame when the spec leaves it 0; a frame of another size, an odd
// size, a null or short buffer is rejected and counted. The MP4 is created at the first
// frame; a camera that never received one has no MP4.
//
// Threading: push() from any number of producer threads; counters(), ok(), error() from
// any thread; finish() once, from the controlling thread. The encoder thread catches
// everything; a failure stops encoding and shows in ok()/error().
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "capture_svc/recorder/samples.hpp"
#include "capture_svc/recorder/stream_writer.hpp"
#include "capture_svc/recorder/video_encoder.hpp"

namespace egomi::recorder {

struct CameraSpec {
  std::string name;        // file stem: [a-z0-9_]+
  double fps = 30.0;       // nominal rate (encoder rate control, metadata)
  int width_px = 0;        // 0: taken from the first frame
  int height_px = 0;
};

struct CameraCounters {
  uint64_t received = 0;   // frames offered to push()
  uint64_t encoded = 0;    // frames handed to the encoder (rows of frames.csv)
  uint64_t dropped = 0;    // queue full
  uint64_t rejected = 0;   // bad size, format or buffer
  int width_px = 0;        // 0 before the first frame
  int height_px = 0;
  uint64_t video_bytes = 0;
};

class CameraRecorder {
 public:
  // Creates frames.csv in camera_dir and starts the encoder thread. Throws RecorderError.
  CameraRecorder(CameraSpec spec, const std::string& camera_dir, EncoderOptions encoder,
                 std::size_t queue_frames, std::shared_ptr<SysIo> io, int64_t flush_period_ns);
  ~CameraRecorder();
  CameraRecorder(const CameraRecorder&) = delete;
  CameraRecorder& operator=(const CameraRecorder&) = delete;

  // Queues a copy of the frame; false when dropped, rejected or failed.
  bool push(const FrameView& frame);
  // Hands buffered frames.csv lines to the kernel when due (flusher thread).
  bool flush_if_due(int64_t now_mono_ns);
  // Encodes what is queued, drains the encoder, writes the trailer, fsyncs and closes both
  // files. Returns ok(). Idempotent.
  bool finish();

  const CameraSpec& spec() const { return spec_; }
  CameraCounters counters() const;
  bool ok() const;
  std::string error() const;
  // Relative paths inside the episode folder.
  std::string video_file() const { return "cameras/" + spec_.name + ".mp4"; }
  std::string frames_file() const { return "cameras/" + spec_.name + ".frames.csv"; }
  bool has_video() const { return has_video_.load(); }

 private:
  struct Item {
    std::vector<uint8_t> pixels;
    std::size_t step_bytes = 0;
    PixelFormat format = PixelFormat::kRgb8;
    int64_t stamp_ns = 0;
  };

  void run() noexcept;
  void encode_one(Item& item);
  void set_error(const std::string& message);

  const CameraSpec spec_;
  const std::string video_path_;
  const EncoderOptions encoder_options_;
  const std::size_t queue_frames_;
  const std::shared_ptr<SysIo> io_;
  const int64_t flush_period_ns_;
  StreamWriter frames_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  std::vector<Item> free_;
  std::size_t allocated_ = 0;
  bool stop_ = false;
  int width_px_ = 0;
  int height_px_ = 0;
  std::string error_;

  std::atomic<bool> failed_{false};
  std::atomic<bool> has_video_{false};
  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> encoded_{0};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> rejected_{0};
  std::atomic<uint64_t> video_bytes_{0};

  // Encoder thread only.
  std::unique_ptr<VideoEncoder> encoder_;
  int64_t first_stamp_ns_ = 0;
  int64_t last_pts_ = -1;
  int64_t last_flush_mono_ns_ = 0;
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace egomi::recorder
