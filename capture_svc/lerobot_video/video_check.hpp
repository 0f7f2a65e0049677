// check_dataset_video: an independent read-back of a dataset video with libavformat and
// libavcodec, asserting what LeRobot v2.1 loaders rely on (PROTOCOLS.md §5): exactly
// expected_frames decoded frames, decoded frame i presented at exactly i/fps (pts *
// time_base compared as integers, no tolerance: constant frame rate, first frame at 0),
// every packet decodable, and the codec one LeRobot accepts (or the one asked for).
//
// Threading: a pure function; any thread. Never throws.
#pragma once

#include <cstdint>
#include <string>

namespace egomi::lerobot_video {

struct VideoCheck {
  bool ok = false;
  std::string error;       // the file, the first bad frame and its pts, or libav's text
  int64_t frames = 0;      // frames decoded (up to the first bad one)
  std::string codec_name;  // "av1", "h264", ...
  int width_px = 0;
  int height_px = 0;
  int64_t bad_frame = -1;  // first frame off the grid, -1 if none
  int64_t bad_pts = 0;     // its pts in time_base
  int time_base_num = 0;
  int time_base_den = 0;
};

// expected_codec: "av1", "h264" or "hevc"; empty accepts any of the three.
VideoCheck check_dataset_video(const std::string& path, int64_t expected_frames, int fps,
                               const std::string& expected_codec = "");

}  // namespace egomi::lerobot_video
