// Episode: the `.partial` folder, its writers, the flusher thread and the final rename.
#include "capture_svc/recorder/episode.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "capture_svc/recorder/episode_files.hpp"
#include "capture_svc/recorder/recorder_error.hpp"
#include "capture_svc/recorder/stream_rows.hpp"
#include "services/core/clock.hpp"

namespace egomi::recorder {
namespace {

CsvLine& scratch_line() {
  thread_local CsvLine line;
  return line;
}

}  // namespace

Episode::Episode(const EpisodeOptions& options, const EpisodeMeta& meta, int64_t start_stamp_ns,
                 uint32_t seq)
    : options_(options),
      meta_(meta),
      start_stamp_ns_(start_stamp_ns),
      seq_(seq),
      name_(episode_name(start_stamp_ns, seq)),
      partial_path_(options.output_dir + "/" + name_ + kPartialSuffix),
      final_path_(options.output_dir + "/" + name_),
      flush_period_ns_(s_to_ns(options.flush_period_s)),
      io_(options.io ? options.io : SysIo::system()) {
  make_dirs(options_.output_dir);
  make_dirs(partial_path_ + "/cameras");
  make_dirs(partial_path_ + "/streams");
  fsync_path(options_.output_dir, *io_);
  const std::string streams = partial_path_ + "/streams/";
  vr_ = std::make_unique<StreamWriter>(streams + "vr.csv", vr_csv_header(), io_);
  gripper_left_ = std::make_unique<StreamWriter>(streams + "gripper_left.csv", gripper_csv_header(), io_);
  gripper_right_ = std::make_unique<StreamWriter>(streams + "gripper_right.csv", gripper_csv_header(), io_);
  ee_ = std::make_unique<StreamWriter>(streams + "ee_state.csv", ee_csv_header(), io_);
  write_file_atomic(partial_path_ + "/meta.json", meta_json(false, 0).dump(2) + "\n", io_);
  for (const CameraSpec& spec : options_.cameras) {
    cameras_.push_back(std::make_unique<CameraRecorder>(spec, partial_path_ + "/cameras", options_.encoder,
                                                        options_.queue_frames, io_, flush_period_ns_));
  }
  flusher_ = std::thread([this] { flusher(); });
}

Episode::~Episode() { finish(realtime_ns()); }

std::string Episode::path() const { return complete_.load() ? final_path_ : partial_path_; }

void Episode::fail(const std::string& message) {
  {
    std::lock_guard lock(mutex_);
    if (!error_.empty()) return;
    error_ = message;
  }
  failed_.store(true);
  spdlog::error("recorder: episode {} failed: {}", name_, message);
}

std::string Episode::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

bool Episode::append(StreamWriter& w, const std::string_view line) {
  if (failed_.load(std::memory_order_relaxed)) return false;
  if (!w.append_line(line, monotonic_ns())) {
    fail(w.error());
    return false;
  }
  return true;
}

bool Episode::add_frame(std::string_view camera, const FrameView& frame) {
  if (failed_.load(std::memory_order_relaxed)) return false;
  for (auto& c : cameras_) {
    if (c->spec().name == camera) {
      const bool queued = c->push(frame);
      if (!c->ok()) fail(c->error());
      return queued;
    }
  }
  return false;
}

bool Episode::add_vr(const VrSample& s) {
  CsvLine& line = scratch_line();
  vr_csv_row(line, s);
  return append(*vr_, line.finish());
}

bool Episode::add_gripper(Side side, const GripperSample& s) {
  CsvLine& line = scratch_line();
  gripper_csv_row(line, s);
  return append(side == Side::kLeft ? *gripper_left_ : *gripper_right_, line.finish());
}

bool Episode::add_ee(const EeSample& s) {
  CsvLine& line = scratch_line();
  ee_csv_row(line, s);
  return append(*ee_, line.finish());
}

void Episode::flusher() noexcept {
  const auto period = std::chrono::nanoseconds(std::max<int64_t>(flush_period_ns_ / 2, 1'000'000));
  try {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      cv_.wait_for(lock, period, [this] { return stop_; });
      if (stop_) break;
      lock.unlock();
      const int64_t now = monotonic_ns();
      for (StreamWriter* w : {vr_.get(), gripper_left_.get(), gripper_right_.get(), ee_.get()}) {
        if (!w->flush_if_due(now, flush_period_ns_)) fail(w->error());
      }
      for (auto& c : cameras_) {
        if (!c->flush_if_due(now) || !c->ok()) fail(c->error());
      }
      lock.lock();
    }
  } catch (const std::exception& e) {
    fail(std::string("flusher: ") + e.what());
  }
}

bool Episode::finish(int64_t stop_stamp_ns) {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return complete_.load();
    finished_ = true;
    stop_ = true;
  }
  cv_.notify_all();
  if (flusher_.joinable()) flusher_.join();
  for (auto& c : cameras_) {
    if (!c->finish()) fail(c->error());
  }
  for (StreamWriter* w : {vr_.get(), gripper_left_.get(), gripper_right_.get(), ee_.get()}) {
    if (w != nullptr && !w->finish()) fail(w->error());
  }
  try {
    if (failed_.load()) {
      // Best effort: the disk may be full. The folder keeps its `.partial` name either way.
      write_file_atomic(partial_path_ + "/meta.json", meta_json(false, stop_stamp_ns).dump(2) + "\n", io_);
      return false;
    }
    write_file_atomic(partial_path_ + "/meta.json", meta_json(true, stop_stamp_ns).dump(2) + "\n", io_);
    fsync_path(partial_path_ + "/cameras", *io_);
    fsync_path(partial_path_ + "/streams", *io_);
    fsync_path(partial_path_, *io_);
    rename_and_sync(partial_path_, final_path_, *io_);
    complete_.store(true);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  return complete_.load();
}

std::vector<std::pair<std::string, CameraCounters>> Episode::camera_counters() const {
  std::vector<std::pair<std::string, CameraCounters>> out;
  for (const auto& c : cameras_) out.emplace_back(c->spec().name, c->counters());
  return out;
}

StreamCounters Episode::stream_counters() const {
  return {vr_->rows(), gripper_left_->rows(), gripper_right_->rows(), ee_->rows()};
}

uint64_t Episode::bytes() const {
  uint64_t total = vr_->bytes() + gripper_left_->bytes() + gripper_right_->bytes() + ee_->bytes();
  for (const auto& c : cameras_) total += c->counters().video_bytes;
  return total;
}

nlohmann::json Episode::meta_json(bool complete, int64_t stop_stamp_ns) const {
  using nlohmann::json;
  json cameras = json::array();
  for (std::size_t i = 0; i < options_.cameras.size(); ++i) {
    const CameraSpec& spec = options_.cameras[i];
    CameraCounters k;
    bool has_video = false;
    if (i < cameras_.size()) {
      k = cameras_[i]->counters();
      has_video = cameras_[i]->has_video();
    }
    const EncoderOptions& e = options_.encoder;
    cameras.push_back({{"name", spec.name},
                       {"file", has_video ? json("cameras/" + spec.name + ".mp4") : json(nullptr)},
                       {"frames_file", "cameras/" + spec.name + ".frames.csv"},
                       {"width_px", k.width_px != 0 ? k.width_px : spec.width_px},
                       {"height_px", k.height_px != 0 ? k.height_px : spec.height_px},
                       {"fps", spec.fps},
                       {"codec", "h264"},
                       {"encoder", e.codec},
                       {"preset", e.preset},
                       {"crf", e.crf},
                       {"gop_frames", e.gop_frames > 0 ? e.gop_frames : std::max(1, static_cast<int>(spec.fps + 0.5))},
                       {"pix_fmt", "yuv420p"},
                       {"container", "mp4-fragmented"},
                       {"time_base", "1/90000"},
                       {"frames_received", k.received},
                       {"frames_encoded", k.encoded},
                       {"frames_dropped", k.dropped},
                       {"frames_rejected", k.rejected}});
  }
  const auto stream = [](const char* file, const std::unique_ptr<StreamWriter>& w) {
    return json{{"file", file}, {"rows", w ? w->rows() : 0}};
  };
  std::string error_text = error();
  return {{"format", kRawEpisodeFormat},
          {"format_version", kRawEpisodeFormatVersion},
          {"software_version", meta_.software_version},
          {"episode", name_},
          {"seq", seq_},
          {"complete", complete},
          {"start_stamp_ns", start_stamp_ns_},
          {"start_utc", utc_iso8601(start_stamp_ns_)},
          {"stop_stamp_ns", stop_stamp_ns != 0 ? json(stop_stamp_ns) : json(nullptr)},
          {"stop_utc", stop_stamp_ns != 0 ? json(utc_iso8601(stop_stamp_ns)) : json(nullptr)},
          {"task_prompt", meta_.task_prompt},
          {"start_source", meta_.start_source},
          {"rig_calibration", rig_to_json(meta_.rig)},
          {"cameras", cameras},
          {"streams",
           {{"vr", stream("streams/vr.csv", vr_)},
            {"gripper_left", stream("streams/gripper_left.csv", gripper_left_)},
            {"gripper_right", stream("streams/gripper_right.csv", gripper_right_)},
            {"ee_state", stream("streams/ee_state.csv", ee_)}}},
          {"flush_period_s", options_.flush_period_s},
          {"error", error_text.empty() ? json(nullptr) : json(error_text)},
          {"extra", meta_.extra}};
}

}  // namespace egomi::recorder
