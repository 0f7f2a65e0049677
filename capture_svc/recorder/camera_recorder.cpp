// CameraRecorder: bounded queue, encoder thread, frame stamps.
#include "capture_svc/recorder/camera_recorder.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "capture_svc/recorder/recorder_error.hpp"
#include "capture_svc/recorder/stream_rows.hpp"
#include "services/core/clock.hpp"

namespace egomi::recorder {
namespace {

std::size_t bytes_per_pixel(PixelFormat f) { return f == PixelFormat::kMono8 ? 1 : 3; }

}  // namespace

CameraRecorder::CameraRecorder(CameraSpec spec, const std::string& camera_dir, EncoderOptions encoder,
                               std::size_t queue_frames, std::shared_ptr<SysIo> io,
                               int64_t flush_period_ns)
    : spec_(std::move(spec)),
      video_path_(camera_dir + "/" + spec_.name + ".mp4"),
      encoder_options_(std::move(encoder)),
      queue_frames_(queue_frames > 0 ? queue_frames : 1),
      io_(std::move(io)),
      flush_period_ns_(flush_period_ns),
      frames_(camera_dir + "/" + spec_.name + ".frames.csv", frames_csv_header(), io_),
      width_px_(spec_.width_px),
      height_px_(spec_.height_px) {
  last_flush_mono_ns_ = monotonic_ns();
  thread_ = std::thread([this] { run(); });
}

CameraRecorder::~CameraRecorder() { finish(); }

bool CameraRecorder::push(const FrameView& f) {
  received_.fetch_add(1, std::memory_order_relaxed);
  if (failed_.load(std::memory_order_relaxed)) return false;
  const bool valid = f.data != nullptr && f.width_px > 0 && f.height_px > 0 && f.width_px % 2 == 0 &&
                     f.height_px % 2 == 0 &&
                     f.step_bytes >= static_cast<std::size_t>(f.width_px) * bytes_per_pixel(f.format);
  Item item;
  {
    std::lock_guard lock(mutex_);
    if (!valid || stop_ || (width_px_ != 0 && (f.width_px != width_px_ || f.height_px != height_px_))) {
      rejected_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    if (width_px_ == 0) {
      width_px_ = f.width_px;
      height_px_ = f.height_px;
    }
    if (!free_.empty()) {
      item = std::move(free_.back());
      free_.pop_back();
    } else if (allocated_ < queue_frames_) {
      ++allocated_;
    } else {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
  }
  // Copy outside the lock: the slot is ours until it is queued.
  const std::size_t row = static_cast<std::size_t>(f.width_px) * bytes_per_pixel(f.format);
  item.pixels.resize(row * static_cast<std::size_t>(f.height_px));
  for (int y = 0; y < f.height_px; ++y) {
    std::memcpy(item.pixels.data() + row * static_cast<std::size_t>(y),
                f.data + f.step_bytes * static_cast<std::size_t>(y), row);
  }
  item.step_bytes = row;
  item.format = f.format;
  item.stamp_ns = f.stamp_ns;
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(item));
  }
  cv_.notify_one();
  return true;
}

void CameraRecorder::set_error(const std::string& message) {
  {
    std::lock_guard lock(mutex_);
    if (!error_.empty()) return;
    error_ = "camera " + spec_.name + ": " + message;
  }
  failed_.store(true);
  spdlog::error("recorder: camera {}: {}", spec_.name, message);
}

void CameraRecorder::encode_one(Item& item) {
  if (failed_.load()) return;
  if (!encoder_) {
    int w = 0;
    int h = 0;
    {
      std::lock_guard lock(mutex_);
      w = width_px_;
      h = height_px_;
    }
    encoder_ = std::make_unique<VideoEncoder>(FileWriter::create(video_path_, io_), w, h, spec_.fps,
                                              encoder_options_);
    has_video_.store(true);
    first_stamp_ns_ = item.stamp_ns;
  }
  // pts from the capture stamp (1/90000 s since the first frame), kept strictly increasing.
  const double since_first_s = static_cast<double>(item.stamp_ns - first_stamp_ns_) * 1e-9;
  int64_t pts = std::llround(since_first_s * VideoEncoder::kTimeBaseDen);
  if (pts <= last_pts_) pts = last_pts_ + 1;
  last_pts_ = pts;
  if (!encoder_->encode(item.pixels.data(), item.step_bytes, item.format, pts)) {
    set_error(encoder_->error());
    return;
  }
  CsvLine line;
  frames_csv_row(line, static_cast<int64_t>(encoded_.load()), item.stamp_ns, pts);
  const int64_t now = monotonic_ns();
  if (!frames_.append_line(line.finish(), now)) {
    set_error(frames_.error());
    return;
  }
  encoded_.fetch_add(1);
  video_bytes_.store(encoder_->bytes());
  if (now - last_flush_mono_ns_ >= flush_period_ns_) {
    last_flush_mono_ns_ = now;
    if (!encoder_->flush()) set_error(encoder_->error());
  }
}

void CameraRecorder::run() noexcept {
  try {
    for (;;) {
      Item item;
      {
        std::unique_lock lock(mutex_);
        cv_.wait_for(lock, std::chrono::nanoseconds(flush_period_ns_), [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) {
          if (stop_) break;
          lock.unlock();
          if (encoder_ && !failed_.load() && !encoder_->flush()) set_error(encoder_->error());
          continue;
        }
        item = std::move(queue_.front());
        queue_.pop_front();
      }
      encode_one(item);
      std::lock_guard lock(mutex_);
      free_.push_back(std::move(item));
    }
    if (encoder_ && !encoder_->finish() && !failed_.load()) set_error(encoder_->error());
    if (encoder_) video_bytes_.store(encoder_->bytes());
  } catch (const std::exception& e) {
    set_error(e.what());
  } catch (...) {
    set_error("unknown exception in the encoder thread");
  }
}

bool CameraRecorder::flush_if_due(int64_t now_mono_ns) {
  if (!frames_.flush_if_due(now_mono_ns, flush_period_ns_)) {
    set_error(frames_.error());
    return false;
  }
  return true;
}

bool CameraRecorder::finish() {
  if (finished_) return ok();
  finished_ = true;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  if (!frames_.finish() && !failed_.load()) set_error(frames_.error());
  return ok();
}

CameraCounters CameraRecorder::counters() const {
  CameraCounters c;
  c.received = received_.load();
  c.encoded = encoded_.load();
  c.dropped = dropped_.load();
  c.rejected = rejected_.load();
  c.video_bytes = video_bytes_.load();
  std::lock_guard lock(mutex_);
  c.width_px = width_px_;
  c.height_px = height_px_;
  return c;
}

bool CameraRecorder::ok() const { return !failed_.load(); }

std::string CameraRecorder::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace egomi::recorder
