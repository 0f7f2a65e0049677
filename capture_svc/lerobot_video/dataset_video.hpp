// One camera's video of one LeRobot v2.1 episode (PROTOCOLS.md §5): constant frame rate,
// row i presented at exactly i/fps, one frame per parquet row, made from a raw episode's
// camera MP4 (docs/raw_episode.md) and a row -> source frame mapping that the conversion
// pipeline derives from frames.csv.
//
// Two paths:
//   - remux: options.allow_remux and the mapping is the identity over every source frame
//     (row i = frame i, rows = packets in the source). The H.264 packets are copied
//     unchanged into a plain (non-fragmented) MP4 with pts = display index i in 1/fps and
//     dts = decode index - reorder delay (monotonic, <= pts; x264's B-frames). The result
//     is H.264 whatever options.codec says (VideoResult.codec_name tells).
//   - encode: the source is decoded once in order on a decoder thread, frames go through a
//     bounded queue (kQueueFrames) to the encoder on the calling thread; row i gets the
//     decoded frame source_frame_of_row[i] (repeats re-sent, unmapped frames dropped),
//     pts = i in 1/fps, yuv420p, gop_frames, crf, preset.
//
// The file is written as out_path + ".tmp", fsynced and renamed to out_path on success;
// on any failure the .tmp is removed and out_path is not touched.
//
// Threading: write_dataset_video may run on several threads at once (one video each); it
// starts one decoder thread of its own on the encode path. Never throws: failures are
// VideoResult.ok = false with error naming the file (and frame or row) and libav's text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "capture_svc/lerobot_video/image_stats.hpp"

namespace egomi::lerobot_video {

enum class VideoCodec { kAv1, kH264 };

struct VideoOutputOptions {
  VideoCodec codec = VideoCodec::kAv1;  // LeRobot's default: libsvtav1
  int crf = -1;                         // -1: 30 for AV1 (LeRobot), 23 for H.264 (x264's default)
  int gop_frames = 2;                   // keyframe interval (LeRobot: g=2)
  std::string preset;  // empty: "12" for libsvtav1 (its fastest), "veryfast" for libx264
  int threads = 1;     // encoder threads per video (the pipeline runs episodes in parallel)
  bool allow_remux = true;
};

// The encoder name, crf and preset that options resolve to (defaults filled in).
std::string encoder_name(VideoCodec codec);
int effective_crf(const VideoOutputOptions& options);
std::string effective_preset(const VideoOutputOptions& options);

struct VideoResult {
  bool ok = false;
  std::string error;  // why not: file, frame or row, libav's text
  bool remuxed = false;
  int64_t frames_written = 0;
  int width_px = 0;
  int height_px = 0;
  std::string codec_name;  // "av1" or "h264" (info.json video.codec)
  std::string pix_fmt;     // "yuv420p" (info.json video.pix_fmt)
  ImageStats stats;        // see image_stats.hpp; remux samples keyframes only
  double decode_s = 0.0;   // time spent decoding (decoder thread)
  double encode_s = 0.0;   // time spent in the encoder and muxer (remux: copying)
  double wall_s = 0.0;
};

// Frames the decoder thread may hold ahead of the encoder.
inline constexpr int kQueueFrames = 8;

// Row i of the dataset shows decoded source frame source_frame_of_row[i] (decode order ==
// frames.csv row order). Indices are non-negative and non-decreasing (repeats: a dropped
// camera frame; skips allowed); fps > 0.
VideoResult write_dataset_video(const std::string& source_mp4,
                                const std::vector<int64_t>& source_frame_of_row, int fps,
                                const std::string& out_path, const VideoOutputOptions& options);

}  // namespace egomi::lerobot_video
