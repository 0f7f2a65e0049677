// One raw episode -> one staged episode (or a rejection marker), see episode_converter.hpp.
#include "capture_svc/convert/episode_converter.hpp"

#include <filesystem>
#include <thread>
#include <fstream>

#include "capture_svc/convert/dataset_layout.hpp"
#include "capture_svc/convert/episode_plan.hpp"
#include "capture_svc/convert/feature_stats.hpp"
#include "capture_svc/convert/file_util.hpp"
#include "capture_svc/convert/raw_episode.hpp"
#include "capture_svc/lerobot_video/dataset_video.hpp"
#include "capture_svc/lerobot_video/video_check.hpp"
#include "services/parquet/writer.hpp"
#include "sparks_svc/index_episode.hpp"

namespace egomi::convert {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kTrajectoryPoints = 400;

// Downsampled positions of both hands and the head in the base frame, for the report.
json trajectory(const EpisodePlan& plan) {
  const std::size_t n = plan.frames();
  const std::size_t step = std::max<std::size_t>(1, (n + kTrajectoryPoints - 1) / kTrajectoryPoints);
  json t_s = json::array(), left = json::array(), right = json::array(), head = json::array();
  for (std::size_t i = 0; i < n; i += step) {
    const Row29& s = plan.state[i];
    t_s.push_back(static_cast<double>(i) / plan.fps);
    left.push_back({s[6], s[7], s[8]});
    right.push_back({s[16], s[17], s[18]});
    head.push_back({s[26], s[27], s[28]});
  }
  return {{"t_s", t_s}, {"left", left}, {"right", right}, {"head", head}};
}

lerobot_video::VideoOutputOptions video_options(const ConvertSettings& s) {
  lerobot_video::VideoOutputOptions o;
  o.codec = s.codec == OutputCodec::kAv1 ? lerobot_video::VideoCodec::kAv1 : lerobot_video::VideoCodec::kH264;
  o.crf = s.crf;
  o.preset = s.preset;
  // The recorded stream is H.264 and info.json gives one codec per camera: only an H.264
  // dataset can mix remuxed and encoded episodes.
  o.allow_remux = s.allow_remux && s.codec == OutputCodec::kH264;
  return o;
}

// The plan's rows as the parquet columns: state and action row after row, timestamp = i / fps
// (float32, as stored), frame_index = i.
struct Columns {
  std::vector<float> state, action, timestamp;
  std::vector<int64_t> frame_index;
  std::vector<int64_t> keyframes;  // SPARKS, keyframes_K per row
  int keyframes_K = 0;
};

Columns columns_of(const EpisodePlan& plan, const ConvertSettings& settings) {
  const std::size_t n = plan.frames();
  Columns c;
  c.state.reserve(n * 29);
  c.action.reserve(n * 29);
  for (std::size_t i = 0; i < n; ++i) {
    c.state.insert(c.state.end(), plan.state[i].begin(), plan.state[i].end());
    c.action.insert(c.action.end(), plan.action[i].begin(), plan.action[i].end());
    c.timestamp.push_back(static_cast<float>(static_cast<double>(i) / plan.fps));
    c.frame_index.push_back(static_cast<int64_t>(i));
  }
  c.keyframes_K = settings.sparks.keyframes_K;
  c.keyframes = sparks::index_episode_from_state(c.state, settings.rot6d_layout, settings.sparks);
  return c;
}

std::string write_frames(const Columns& c, const std::string& path) {
  std::string error;
  auto w = parquet::Writer::open(path, staged_schema(c.keyframes_K), {}, &error);
  if (!w) return error;
  const parquet::ColumnValues cols[] = {std::span<const float>(c.state), std::span<const float>(c.action),
                                        std::span<const float>(c.timestamp), std::span<const int64_t>(c.frame_index),
                                        std::span<const int64_t>(c.keyframes)};
  if (!w->append_columns(static_cast<int64_t>(c.timestamp.size()), cols) || !w->close()) return w->error();
  return {};
}

json column_stats(const Columns& c) {
  const std::vector<double> timestamp(c.timestamp.begin(), c.timestamp.end());
  const std::vector<double> frame_index(c.frame_index.begin(), c.frame_index.end());
  return {{kStateKey, vector_stats(c.state, 29)},
          {kActionKey, vector_stats(c.action, 29)},
          {"timestamp", scalar_stats(timestamp)},
          {"frame_index", scalar_stats(frame_index)},
          {sparks::kKeyframesKey, vector_stats(std::span<const int64_t>(c.keyframes), c.keyframes_K)}};
}

EpisodeOutcome reject(EpisodeOutcome out, Reasons reasons, const std::string& dataset, const std::string& fingerprint) {
  out.kind = OutcomeKind::kRejected;
  out.reasons = std::move(reasons);
  json r = json::array();
  for (const Reason& x : out.reasons) r.push_back(to_json(x));
  const json marker = {{"raw_episode", out.raw_name}, {"raw_path", out.raw_path}, {"settings", json::parse(fingerprint)},
                       {"reasons", r}};
  if (std::string err = write_file_atomic(rejected_marker(dataset, out.raw_name), marker.dump(1) + "\n"); !err.empty()) {
    out.kind = OutcomeKind::kFailed;
    out.error = err;
  }
  return out;
}

Reason video_reason(const std::string& code, const std::string& camera, const std::string& message) {
  Reason r;
  r.code = code;
  r.where = camera;
  r.message = camera + ": " + message;
  r.value = r.limit = r.at_s = std::numeric_limits<double>::quiet_NaN();
  return r;
}

// A resumable result already in the dataset for these settings, if any.
std::optional<EpisodeOutcome> resumed(const std::string& dataset, const std::string& raw_name,
                                      const std::string& fingerprint, EpisodeOutcome out) {
  const json settings = json::parse(fingerprint);
  if (auto j = read_json_file(staged_episode_dir(dataset, raw_name) + "/episode.json")) {
    if ((*j)["settings"] == settings) {
      out.kind = OutcomeKind::kResumed;
      out.frames = j->value("frames", int64_t{0});
      out.duration_s = j->value("duration_s", 0.0);
      return out;
    }
  }
  if (auto j = read_json_file(rejected_marker(dataset, raw_name))) {
    if ((*j)["settings"] == settings) {
      out.kind = OutcomeKind::kResumedRejected;
      for (const json& r : (*j)["reasons"]) out.reasons.push_back(reason_from_json(r));
      return out;
    }
  }
  return std::nullopt;
}

}  // namespace

std::string staging_dir(const std::string& dataset) { return dataset + "/.egomi/staged"; }
std::string staged_episode_dir(const std::string& dataset, const std::string& raw_name) {
  return staging_dir(dataset) + "/" + raw_name;
}
std::string rejected_marker(const std::string& dataset, const std::string& raw_name) {
  return dataset + "/.egomi/rejected/" + raw_name + ".json";
}

EpisodeOutcome convert_episode(const std::string& raw_folder, const std::string& dataset,
                               const ConvertSettings& settings, std::counting_semaphore<>* video_slots) {
  const std::string fingerprint = settings_fingerprint(settings);
  EpisodeOutcome out;
  out.raw_path = raw_folder;
  out.raw_name = fs::path(raw_folder).filename().string();
  if (auto r = resumed(dataset, out.raw_name, fingerprint, out)) return *r;

  ReadResult read = read_raw_episode(raw_folder);
  if (!read.episode) {
    Reason r = video_reason("unreadable", "", read.error);
    r.message = read.error;
    return reject(out, {r}, dataset, fingerprint);
  }
  PlanResult planned = plan_episode(*read.episode, settings);
  if (!planned.plan) return reject(out, std::move(planned.reasons), dataset, fingerprint);
  const EpisodePlan& plan = *planned.plan;

  const std::string final_dir = staged_episode_dir(dataset, out.raw_name);
  const std::string tmp_dir = final_dir + ".tmp";
  std::error_code ec;
  fs::remove_all(tmp_dir, ec);
  fs::create_directories(tmp_dir + "/videos", ec);
  if (ec) {
    out.error = tmp_dir + ": " + ec.message();
    return out;
  }
  // One video per camera, in parallel when slots are given; results in camera order.
  std::vector<lerobot_video::VideoResult> results(plan.cameras.size());
  std::vector<lerobot_video::VideoCheck> checks(plan.cameras.size());
  auto write_one = [&](std::size_t k) {
    const CameraPlan& cam = plan.cameras[k];
    const std::string path = tmp_dir + "/videos/" + cam.name + ".mp4";
    if (video_slots) video_slots->acquire();
    results[k] = lerobot_video::write_dataset_video(cam.video_path, cam.source_frame_of_row, plan.fps, path,
                                                    video_options(settings));
    if (results[k].ok) {
      checks[k] = lerobot_video::check_dataset_video(path, static_cast<int64_t>(plan.frames()), plan.fps,
                                                     results[k].codec_name);
    }
    if (video_slots) video_slots->release();
  };
  if (video_slots) {
    std::vector<std::thread> threads;
    for (std::size_t k = 0; k < plan.cameras.size(); ++k) threads.emplace_back(write_one, k);
    for (auto& t : threads) t.join();
  } else {
    for (std::size_t k = 0; k < plan.cameras.size(); ++k) write_one(k);
  }
  json cameras = json::array();
  Reasons video_problems;
  for (std::size_t k = 0; k < plan.cameras.size(); ++k) {
    const CameraPlan& cam = plan.cameras[k];
    const lerobot_video::VideoResult& v = results[k];
    if (!v.ok) {
      video_problems.push_back(video_reason("video_write_failed", cam.name, v.error));
      continue;
    }
    if (!checks[k].ok) {
      video_problems.push_back(video_reason("video_check_failed", cam.name, checks[k].error));
      continue;
    }
    cameras.push_back({{"name", cam.name},
                       {"key", video_key(cam.name)},
                       {"width_px", v.width_px},
                       {"height_px", v.height_px},
                       {"codec", v.codec_name},
                       {"pix_fmt", v.pix_fmt},
                       {"remuxed", v.remuxed},
                       {"stats", image_stats(v.stats)},
                       {"max_offset_s", cam.max_offset_s},
                       {"measured_fps", cam.measured_fps},
                       {"max_gap_s", cam.max_gap_s},
                       {"source_frames", cam.source_frames},
                       {"decode_s", v.decode_s},
                       {"encode_s", v.encode_s}});
  }
  if (!video_problems.empty()) {
    fs::remove_all(tmp_dir, ec);
    return reject(out, std::move(video_problems), dataset, fingerprint);
  }
  const Columns columns = columns_of(plan, settings);
  if (std::string err = write_frames(columns, tmp_dir + "/frames.parquet"); !err.empty()) {
    fs::remove_all(tmp_dir, ec);
    out.error = err;
    return out;
  }
  out.frames = static_cast<int64_t>(plan.frames());
  out.duration_s = static_cast<double>(plan.frames() - 1) / plan.fps;
  const json episode = {{"raw_episode", out.raw_name},
                        {"raw_path", raw_folder},
                        {"settings", json::parse(fingerprint)},
                        {"task", plan.task},
                        {"frames", out.frames},
                        {"fps", plan.fps},
                        {"duration_s", out.duration_s},
                        {"t0_ns", plan.t0_ns},
                        {"trimmed_start_s", plan.trimmed_start_s},
                        {"trimmed_end_s", plan.trimmed_end_s},
                        {"alignment",
                         {{"yaw_rad", plan.alignment.yaw_rad},
                          {"used_left", plan.alignment.used_left},
                          {"used_right", plan.alignment.used_right}}},
                        {"cameras", cameras},
                        {"stats", column_stats(columns)},
                        {"trajectory", trajectory(plan)}};
  if (std::string err = write_file_atomic(tmp_dir + "/episode.json", episode.dump() + "\n"); !err.empty()) {
    fs::remove_all(tmp_dir, ec);
    out.error = err;
    return out;
  }
  fs::remove_all(final_dir, ec);
  fs::remove(rejected_marker(dataset, out.raw_name), ec);
  if (std::string err = rename_synced(tmp_dir, final_dir); !err.empty()) {
    out.error = err;
    return out;
  }
  out.kind = OutcomeKind::kConverted;
  return out;
}

}  // namespace egomi::convert
