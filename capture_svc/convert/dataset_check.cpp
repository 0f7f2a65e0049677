// Independent read-back of a published dataset (dataset_check.hpp).
#include "capture_svc/convert/dataset_check.hpp"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "capture_svc/convert/dataset_layout.hpp"
#include "capture_svc/convert/file_util.hpp"
#include "capture_svc/lerobot_video/video_check.hpp"
#include "services/parquet/reader.hpp"

namespace egomi::convert {
using nlohmann::json;

DatasetCheck check_dataset(const std::string& dataset) {
  DatasetCheck c;
  const auto info = read_json_file(dataset + "/meta/info.json");
  if (!info) {
    c.problems.push_back(dataset + "/meta/info.json: missing or not JSON");
    return c;
  }
  const int fps = info->value("fps", 0);
  std::vector<std::pair<std::string, std::string>> videos;  // key, codec
  for (const auto& [key, f] : (*info)["features"].items()) {
    if (f.value("dtype", std::string()) == "video") videos.emplace_back(key, f["info"].value("video.codec", std::string()));
  }
  std::ifstream episodes(dataset + "/meta/episodes.jsonl");
  std::string line;
  int64_t expected_index = 0, expected_episode = 0;
  while (std::getline(episodes, line)) {
    const json e = json::parse(line, nullptr, false);
    if (e.is_discarded()) {
      c.problems.push_back("meta/episodes.jsonl: a line is not JSON");
      continue;
    }
    const int64_t idx = e.value("episode_index", int64_t{-1}), length = e.value("length", int64_t{-1});
    if (idx != expected_episode) c.problems.push_back("meta/episodes.jsonl: episode_index " + std::to_string(idx) + ", expected " + std::to_string(expected_episode));
    ++expected_episode;
    ++c.episodes;
    std::string error;
    const std::string file = data_file(idx);
    const auto p = parquet::read_parquet_file(dataset + "/" + file, &error);
    if (!p) {
      c.problems.push_back(error);
      continue;
    }
    if (p->num_rows != length) c.problems.push_back(file + ": " + std::to_string(p->num_rows) + " rows, episodes.jsonl says " + std::to_string(length));
    const int ts = p->find("timestamp"), fi = p->find("frame_index"), ei = p->find("episode_index"), ii = p->find("index");
    if (ts < 0 || fi < 0 || ei < 0 || ii < 0) {
      c.problems.push_back(file + ": index or timestamp column missing");
      continue;
    }
    for (int64_t r = 0; r < p->num_rows; ++r) {
      const auto k = static_cast<std::size_t>(r);
      const double dt = p->columns[static_cast<std::size_t>(ts)].floats[k] - static_cast<double>(r) / fps;
      if (std::abs(dt) > 1e-4 || p->columns[static_cast<std::size_t>(fi)].ints[k] != r ||
          p->columns[static_cast<std::size_t>(ei)].ints[k] != idx ||
          p->columns[static_cast<std::size_t>(ii)].ints[k] != expected_index + r) {
        c.problems.push_back(file + ": row " + std::to_string(r) + " has a timestamp or index off the grid");
        break;
      }
    }
    expected_index += p->num_rows;
    for (const auto& [key, codec] : videos) {
      const std::string v = video_file(key, idx);
      const lerobot_video::VideoCheck vc = lerobot_video::check_dataset_video(dataset + "/" + v, p->num_rows, fps, codec);
      ++c.videos;
      if (!vc.ok) c.problems.push_back(v + ": " + vc.error);
    }
  }
  if (expected_episode != info->value("total_episodes", int64_t{-1})) {
    c.problems.push_back("meta/info.json: total_episodes " + (*info)["total_episodes"].dump() + ", episodes.jsonl has " + std::to_string(expected_episode));
  }
  if (expected_index != info->value("total_frames", int64_t{-1})) {
    c.problems.push_back("meta/info.json: total_frames " + (*info)["total_frames"].dump() + ", the files hold " + std::to_string(expected_index));
  }
  return c;
}

}  // namespace egomi::convert
