// The remux path of write_dataset_video: the raw episode's H.264 packets copied unchanged
// into a plain MP4 on the exact 1/fps grid, when the mapping is the identity.
//
//   scan_source: one pass over the packets (no decoding): their count, each packet's
//   display index (rank of its pts: packets come in decode order, x264's B-frames reorder
//   them; a packet without pts or cut short fails the scan, and the caller encodes instead),
//   the reorder delay D = max(decode index - display index), the keyframes.
//   remux_to: a second pass writing pts = display index, dts = decode index - D (monotonic,
//   <= pts; the mp4 muxer turns the negative start into an edit list), duration 1, time
//   base 1/fps. Image stats decode only keyframes (intra, standalone): evenly spaced among
//   them, at most LeRobot's sample count for the episode (image_stats.hpp); with the
//   recorder's one-second GOP that is one frame per second.
//
// Threading: pure functions; any thread. Never throw.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "capture_svc/lerobot_video/dataset_video.hpp"

namespace egomi::lerobot_video {

struct SourceScan {
  bool ok = false;
  std::string error;
  std::string codec_name;  // e.g. "h264"
  int width_px = 0;
  int height_px = 0;
  std::vector<int64_t> display_index;  // per packet in decode order
  std::vector<int64_t> keyframes;      // decode indices of key packets
  int64_t reorder_delay = 0;
  int64_t packets() const { return static_cast<int64_t>(display_index.size()); }
};

SourceScan scan_source(const std::string& path);

// Writes out_path (the caller's .tmp) from source with the scan's timing. Fills the
// result's frame count, size, codec, stats and encode_s (copy time) / decode_s (stats).
VideoResult remux_to(const std::string& source, const SourceScan& scan, int fps,
                     const std::string& out_path);

}  // namespace egomi::lerobot_video
