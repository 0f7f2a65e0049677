// write_dataset_video: validate the mapping, choose remux or encode, write out_path.tmp,
// fsync it and rename it into place (or remove it on failure).
#include "capture_svc/lerobot_video/dataset_video.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "capture_svc/lerobot_video/remux.hpp"
#include "capture_svc/lerobot_video/transcode.hpp"

namespace egomi::lerobot_video {
namespace {

std::string check_mapping(const std::vector<int64_t>& map, int fps) {
  if (fps <= 0) return "fps " + std::to_string(fps) + " must be positive";
  if (map.empty()) return "the row -> source frame mapping is empty";
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map[i] < 0)
      return "row " + std::to_string(i) + " maps to negative source frame " +
             std::to_string(map[i]);
    if (i > 0 && map[i] < map[i - 1]) {
      return "row " + std::to_string(i) + " maps to source frame " + std::to_string(map[i]) +
             ", before row " + std::to_string(i - 1) + "'s frame " + std::to_string(map[i - 1]) +
             " (the mapping must be non-decreasing)";
    }
  }
  return "";
}

bool is_identity(const std::vector<int64_t>& map) {
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map[i] != static_cast<int64_t>(i)) return false;
  }
  return true;
}

// fsync(2) of a finished file, so that the rename publishes whole contents.
std::string sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return "open '" + path + "' for fsync: " + std::strerror(errno);
  std::string error;
  if (::fsync(fd) != 0) error = "fsync '" + path + "': " + std::strerror(errno);
  ::close(fd);
  return error;
}

}  // namespace

VideoResult write_dataset_video(const std::string& source_mp4,
                                const std::vector<int64_t>& source_frame_of_row, int fps,
                                const std::string& out_path, const VideoOutputOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  VideoResult r;
  if (std::string bad = check_mapping(source_frame_of_row, fps); !bad.empty()) {
    r.error = "video '" + out_path + "' from '" + source_mp4 + "': " + bad;
    return r;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(source_mp4, ec)) {
    r.error = "source video '" + source_mp4 + "' does not exist or is not a file";
    return r;
  }
  const std::string tmp = out_path + ".tmp";
  std::filesystem::remove(tmp, ec);  // a killed earlier run's leftover

  bool done = false;
  if (options.allow_remux && is_identity(source_frame_of_row)) {
    const SourceScan scan = scan_source(source_mp4);
    if (scan.ok && scan.codec_name == "h264" &&
        scan.packets() == static_cast<int64_t>(source_frame_of_row.size())) {
      r = remux_to(source_mp4, scan, fps, tmp);
      done = true;
    }
  }
  if (!done) r = transcode_to(source_mp4, source_frame_of_row, fps, tmp, options);
  if (r.ok) {
    std::string error = sync_file(tmp);
    if (error.empty() && std::rename(tmp.c_str(), out_path.c_str()) != 0) {
      error = "rename '" + tmp + "' to '" + out_path + "': " + std::strerror(errno);
    }
    if (!error.empty()) {
      r.ok = false;
      r.error = error;
    }
  }
  if (!r.ok) std::filesystem::remove(tmp, ec);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace egomi::lerobot_video
