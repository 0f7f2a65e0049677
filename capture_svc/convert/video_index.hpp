// A cheap look at a recorded video without decoding it: libavformat's demuxer counts the
// video packets (one per frame for the recorder's H.264 MP4) and says whether the stream
// opens at all. Validation compares the count with frames.csv before any decoding; the
// full decode happens once, while the dataset video is written.
//
// Threading: a pure function; any thread.
#pragma once

#include <cstdint>
#include <string>

namespace egomi::convert {

struct VideoIndex {
  bool ok = false;
  std::string error;       // why it did not open (libav's text)
  std::string codec;       // e.g. "h264"
  int width_px = 0, height_px = 0;
  int64_t packets = 0;     // video packets read until end of file or the first read error
  bool read_error = false; // the file ended in a damaged packet or fragment
};

VideoIndex index_video(const std::string& path);

}  // namespace egomi::convert
