// Reads an MP4 back with libavformat/libavcodec and decodes every frame: the check that a
// recorded video is valid (tests, the benchmark, `egomi_record check`). A file cut short
// by a crash decodes up to its last complete fragment; frames counts what decoded.
//
// Threading: a pure function; any thread.
#pragma once

#include <cstdint>
#include <string>

namespace egomi::recorder {

struct VideoProbe {
  bool ok = false;          // opened, has a video stream, decoding reached the end
  std::string error;        // why not, with libav's text
  std::string codec;        // e.g. "h264"
  int width_px = 0;
  int height_px = 0;
  int64_t frames = 0;       // frames decoded
  int64_t first_pts = 0;    // in the stream's time base
  int64_t last_pts = 0;
  int time_base_num = 0;
  int time_base_den = 0;
};

VideoProbe probe_video(const std::string& path);

}  // namespace egomi::recorder
