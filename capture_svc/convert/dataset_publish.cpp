// Publishing staged episodes as a LeRobot v2.1 dataset (dataset_publish.hpp).
#include "capture_svc/convert/dataset_publish.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "capture_svc/convert/dataset_layout.hpp"
#include "capture_svc/convert/episode_converter.hpp"
#include "capture_svc/convert/file_util.hpp"
#include "services/parquet/reader.hpp"
#include "services/parquet/writer.hpp"
#include "sparks_svc/sparks_params.hpp"

namespace egomi::convert {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Staged {
  std::string dir;
  json episode;
};

json index_stats(int64_t first, int64_t n) {
  const double mean = static_cast<double>(first) + static_cast<double>(n - 1) / 2.0;
  const double stdev = std::sqrt((static_cast<double>(n) * static_cast<double>(n) - 1.0) / 12.0);
  return {{"min", {first}}, {"max", {first + n - 1}}, {"mean", {mean}}, {"std", {stdev}}, {"count", {n}}};
}

json constant_stats(int64_t v, int64_t n) {
  return {{"min", {v}}, {"max", {v}}, {"mean", {static_cast<double>(v)}}, {"std", {0.0}}, {"count", {n}}};
}

// Frames file with the dataset-wide columns added.
std::string write_published_frames(const std::string& staged_file, const std::string& out, int64_t episode_index,
                                   int64_t first_index, int64_t task_index, int keyframes_K) {
  std::string error;
  const auto in = parquet::read_parquet_file(staged_file, &error);
  if (!in) return error;
  const int s = in->find(kStateKey), a = in->find(kActionKey), t = in->find("timestamp"), f = in->find("frame_index"),
            k = in->find(sparks::kKeyframesKey);
  if (s < 0 || a < 0 || t < 0 || f < 0 || k < 0) return staged_file + ": a staged column is missing";
  const auto n = in->num_rows;
  std::vector<int64_t> ep(static_cast<std::size_t>(n), episode_index), index(static_cast<std::size_t>(n)),
      task(static_cast<std::size_t>(n), task_index);
  for (int64_t i = 0; i < n; ++i) index[static_cast<std::size_t>(i)] = first_index + i;
  parquet::WriterOptions options;
  options.key_value_metadata = {{"huggingface", huggingface_metadata(keyframes_K)}};
  options.fsync_on_close = true;
  fs::create_directories(fs::path(out).parent_path());
  auto w = parquet::Writer::open(out, published_schema(keyframes_K), options, &error);
  if (!w) return error;
  const parquet::ColumnValues cols[] = {std::span<const float>(in->columns[static_cast<std::size_t>(s)].floats),
                                        std::span<const float>(in->columns[static_cast<std::size_t>(a)].floats),
                                        std::span<const float>(in->columns[static_cast<std::size_t>(t)].floats),
                                        std::span<const int64_t>(in->columns[static_cast<std::size_t>(f)].ints),
                                        std::span<const int64_t>(ep),
                                        std::span<const int64_t>(index),
                                        std::span<const int64_t>(task),
                                        std::span<const int64_t>(in->columns[static_cast<std::size_t>(k)].ints)};
  if (!w->append_columns(n, cols) || !w->close()) return w->error();
  return {};
}

std::string jsonl(const std::vector<json>& lines) {
  std::string s;
  for (const json& j : lines) s += j.dump() + "\n";
  return s;
}

// Replaces dataset/<name> by built/<name>.
std::string swap_in(const std::string& dataset, const std::string& built, const std::string& name) {
  std::error_code ec;
  const std::string target = dataset + "/" + name, old = dataset + "/.egomi/old." + name;
  fs::remove_all(old, ec);
  if (fs::exists(target)) {
    if (std::string e = rename_synced(target, old); !e.empty()) return e;
  }
  if (std::string e = rename_synced(built + "/" + name, target); !e.empty()) return e;
  fs::remove_all(old, ec);
  return {};
}

}  // namespace

std::vector<std::string> list_staged(const std::string& dataset) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(staging_dir(dataset), ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && !name.ends_with(".tmp") && fs::exists(e.path() / "episode.json")) {
      out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

PublishResult publish_dataset(const std::string& dataset, const std::vector<std::string>& staged_dirs) {
  PublishResult r;
  std::vector<Staged> eps;
  for (const std::string& d : staged_dirs) {
    auto j = read_json_file(d + "/episode.json");
    if (!j) {
      r.error = d + "/episode.json: missing or not JSON";
      return r;
    }
    eps.push_back({d, std::move(*j)});
  }
  std::sort(eps.begin(), eps.end(), [](const Staged& a, const Staged& b) {
    return a.episode["raw_episode"].get<std::string>() < b.episode["raw_episode"].get<std::string>();
  });
  for (std::size_t i = 1; i < eps.size(); ++i) {
    if (eps[i].episode["raw_episode"] == eps[i - 1].episode["raw_episode"]) {
      r.error = "raw episode " + eps[i].episode["raw_episode"].get<std::string>() + " is staged twice: " +
                eps[i - 1].dir + " and " + eps[i].dir;
      return r;
    }
    if (eps[i].episode["settings"] != eps[0].episode["settings"]) {
      r.error = eps[i].dir + " was converted with settings " + eps[i].episode["settings"].dump() + ", " + eps[0].dir +
                " with " + eps[0].episode["settings"].dump();
      return r;
    }
  }
  const json settings = eps.empty() ? json::object() : eps[0].episode["settings"];
  const int fps = settings.value("fps", 30);
  const int keyframes_K = settings.contains("sparks") ? settings["sparks"].value("keyframes_K", 4) : 4;

  // Every episode must have the same cameras with the same size and codec.
  std::vector<VideoFeature> videos;
  if (!eps.empty()) {
    for (const json& c : eps[0].episode["cameras"]) {
      videos.push_back({c["key"], c["width_px"], c["height_px"], c["codec"], c["pix_fmt"]});
    }
  }
  for (const Staged& e : eps) {
    std::vector<VideoFeature> mine;
    for (const json& c : e.episode["cameras"]) mine.push_back({c["key"], c["width_px"], c["height_px"], c["codec"], c["pix_fmt"]});
    const bool same = mine.size() == videos.size() &&
                      std::equal(mine.begin(), mine.end(), videos.begin(), [](const VideoFeature& a, const VideoFeature& b) {
                        return a.key == b.key && a.width_px == b.width_px && a.height_px == b.height_px &&
                               a.codec == b.codec && a.pix_fmt == b.pix_fmt;
                      });
    if (!same) {
      r.error = e.dir + ": its cameras (names, sizes, codecs) differ from " + eps[0].dir +
                "'s; one dataset holds one camera set";
      return r;
    }
  }

  const std::string built = dataset + "/.egomi/publish.tmp";
  std::error_code ec;
  fs::remove_all(built, ec);
  fs::create_directories(built + "/data", ec);
  fs::create_directories(built + "/videos", ec);
  fs::create_directories(built + "/meta", ec);
  if (ec) {
    r.error = built + ": " + ec.message();
    return r;
  }
  std::map<std::string, int64_t> task_index;
  std::vector<json> tasks, episodes, stats;
  int64_t frames = 0;
  for (std::size_t i = 0; i < eps.size(); ++i) {
    const json& e = eps[i].episode;
    const auto idx = static_cast<int64_t>(i);
    const std::string task = e.value("task", std::string());
    auto [it, fresh] = task_index.emplace(task, static_cast<int64_t>(task_index.size()));
    if (fresh) tasks.push_back({{"task_index", it->second}, {"task", task}});
    const int64_t n = e["frames"].get<int64_t>();
    if (std::string err = write_published_frames(eps[i].dir + "/frames.parquet", built + "/" + data_file(idx), idx,
                                                 frames, it->second, keyframes_K);
        !err.empty()) {
      r.error = err;
      return r;
    }
    json s = e["stats"];
    for (const json& c : e["cameras"]) {
      const std::string key = c["key"];
      if (std::string err = link_or_copy(eps[i].dir + "/videos/" + c["name"].get<std::string>() + ".mp4",
                                         built + "/" + video_file(key, idx));
          !err.empty()) {
        r.error = err;
        return r;
      }
      s[key] = c["stats"];
    }
    s["episode_index"] = constant_stats(idx, n);
    s["index"] = index_stats(frames, n);
    s["task_index"] = constant_stats(it->second, n);
    episodes.push_back({{"episode_index", idx}, {"tasks", {task}}, {"length", n}});
    stats.push_back({{"episode_index", idx}, {"stats", s}});
    frames += n;
  }
  const auto n_eps = static_cast<int64_t>(eps.size());
  const json info = {
      {"codebase_version", kCodebaseVersion},
      {"robot_type", settings.value("robot_type", std::string("egomi_rby1_yam"))},
      {"total_episodes", n_eps},
      {"total_frames", frames},
      {"total_tasks", static_cast<int64_t>(tasks.size())},
      {"total_videos", n_eps * static_cast<int64_t>(videos.size())},
      {"total_chunks", n_eps == 0 ? 0 : (n_eps - 1) / kChunkSize + 1},
      {"chunks_size", kChunkSize},
      {"fps", fps},
      {"splits", {{"train", "0:" + std::to_string(n_eps)}}},
      {"data_path", kDataPath},
      {"video_path", kVideoPath},
      {"features", info_features(fps, videos, keyframes_K)},
      {"egomi",
       {{"rot6d_layout", settings.value("rot6d_layout", std::string("columns"))},
        {"frame", "robot base B (z up, x forward), from the VR-to-base alignment at each episode's first step"},
        {"state", "29-D [r6 L, p3 L, g L, r6 R, p3 R, g R, r6 H, p3 H], absolute, measured gripper closure"},
        {"action", "29-D, same poses, gripper closure commanded by the trigger (drive-by-wire intent)"},
        {"sparks", settings.value("sparks", json::object())},
        {"settings", settings}}}};
  const std::pair<const char*, std::string> files[] = {{"meta/info.json", info.dump(4) + "\n"},
                                                       {"meta/episodes.jsonl", jsonl(episodes)},
                                                       {"meta/tasks.jsonl", jsonl(tasks)},
                                                       {"meta/episodes_stats.jsonl", jsonl(stats)}};
  for (const auto& [name, content] : files) {
    if (std::string err = write_file_atomic(built + "/" + name, content); !err.empty()) {
      r.error = err;
      return r;
    }
  }
  for (const char* d : {"data", "videos", "meta"}) {
    if (std::string err = swap_in(dataset, built, d); !err.empty()) {
      r.error = err;
      return r;
    }
  }
  fs::remove_all(built, ec);
  r.ok = true;
  r.episodes = n_eps;
  r.frames = frames;
  r.tasks = static_cast<int64_t>(tasks.size());
  return r;
}

}  // namespace egomi::convert
