// check_episode: meta, streams and videos of a raw episode read back.
#include "capture_svc/recorder/episode_check.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "capture_svc/recorder/episode_files.hpp"
#include "capture_svc/recorder/episode_meta.hpp"
#include "capture_svc/recorder/video_probe.hpp"

namespace egomi::recorder {
namespace {

namespace fs = std::filesystem;

bool read_text(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

// Counts complete rows of a CSV with a header; problems for wrong column counts.
StreamCheck check_csv(const std::string& dir, const std::string& file, std::vector<std::string>& problems) {
  StreamCheck c;
  c.file = file;
  std::string text;
  if (!read_text(dir + "/" + file, text)) {
    problems.push_back(file + ": cannot be read");
    return c;
  }
  const auto header_end = text.find('\n');
  if (header_end == std::string::npos) {
    problems.push_back(file + ": no header line");
    return c;
  }
  const auto columns = std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(header_end), ',') + 1;
  std::size_t pos = header_end + 1;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      c.truncated_last_line = true;
      break;
    }
    const auto n = std::count(text.begin() + static_cast<std::ptrdiff_t>(pos),
                              text.begin() + static_cast<std::ptrdiff_t>(nl), ',') + 1;
    if (n != columns) {
      problems.push_back(file + ": line " + std::to_string(c.rows + 2) + " has " + std::to_string(n) +
                         " columns, the header " + std::to_string(columns));
    }
    ++c.rows;
    pos = nl + 1;
  }
  return c;
}

EpisodeCheck check_episode_unguarded(const std::string& path_in, EpisodeCheck& r) {
  std::string path = path_in;
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  const std::string suffix = kPartialSuffix;
  r.partial = path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  std::string text;
  nlohmann::json meta;
  if (!read_text(path + "/meta.json", text)) {
    r.problems.push_back("meta.json: cannot be read");
  } else {
    meta = nlohmann::json::parse(text, nullptr, false);
    if (meta.is_discarded() || !meta.is_object()) {
      r.problems.push_back("meta.json: not valid JSON");
    } else if (meta.value("format", "") != kRawEpisodeFormat ||
               meta.value("format_version", 0) != kRawEpisodeFormatVersion) {
      r.problems.push_back("meta.json: unknown format or version");
    } else {
      r.meta_ok = true;
    }
  }
  const bool complete = !r.partial;
  for (const char* key : {"vr", "gripper_left", "gripper_right", "ee_state"}) {
    const std::string file = std::string("streams/") + key + ".csv";
    StreamCheck s = check_csv(path, file, r.problems);
    if (complete && s.truncated_last_line) r.problems.push_back(file + ": last line incomplete");
    if (complete && r.meta_ok && meta["streams"][key].value("rows", uint64_t{0}) != s.rows) {
      r.problems.push_back(file + ": " + std::to_string(s.rows) + " rows, meta.json says " +
                           meta["streams"][key]["rows"].dump());
    }
    r.streams.push_back(s);
  }
  if (r.meta_ok) {
    for (const auto& cam : meta["cameras"]) {
      CameraCheck c;
      c.name = cam.value("name", "");
      const StreamCheck frames = check_csv(path, cam.value("frames_file", ""), r.problems);
      c.rows = frames.rows;
      if (complete && frames.truncated_last_line) r.problems.push_back(frames.file + ": last line incomplete");
      // The start-time meta.json of a `.partial` has file null: the video, if any, is at
      // its conventional path.
      std::string video;
      if (cam.contains("file") && cam["file"].is_string()) {
        video = cam["file"].get<std::string>();
      } else if (!complete && fs::exists(path + "/cameras/" + c.name + ".mp4")) {
        video = "cameras/" + c.name + ".mp4";
      }
      if (!video.empty()) {
        const VideoProbe v = probe_video(path + "/" + video);
        c.decoded_frames = v.frames;
        c.width_px = v.width_px;
        c.height_px = v.height_px;
        if (complete) {
          if (!v.ok) r.problems.push_back(video + ": " + v.error);
          if (v.frames != static_cast<int64_t>(c.rows)) {
            r.problems.push_back(video + ": " + std::to_string(v.frames) +
                                 " frames decoded, frames.csv has " + std::to_string(c.rows));
          }
          if (v.width_px != cam.value("width_px", 0) || v.height_px != cam.value("height_px", 0)) {
            r.problems.push_back(video + ": size differs from meta.json");
          }
        }
      } else if (complete && c.rows != 0) {
        r.problems.push_back(c.name + ": frames.csv has rows but there is no video");
      }
      r.cameras.push_back(c);
    }
  }
  if (complete && r.meta_ok && !meta.value("complete", false)) r.problems.push_back("meta.json: complete is false");
  r.intact = complete && r.meta_ok && r.problems.empty();
  return r;
}

}  // namespace

EpisodeCheck check_episode(const std::string& path) {
  EpisodeCheck r;
  try {
    return check_episode_unguarded(path, r);
  } catch (const std::exception& e) {
    r.problems.push_back(std::string("meta.json: unexpected content: ") + e.what());
    r.intact = false;
    return r;
  }
}

}  // namespace egomi::recorder
