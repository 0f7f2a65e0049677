// DatasetEncoder: frames in, one LeRobot dataset MP4 out (libsvtav1 or libx264 through
// libavcodec, yuv420p, a plain non-fragmented MP4). Row i is presented at pts i in time
// base 1/fps; the muxer may pick a finer track timescale (mp4: a multiple of fps), the
// times stay exactly i/fps. Used by write_dataset_video's encode path and, with the same
// settings, by the `convert` benchmark's bare-encoder baseline.
//
// Threading: one thread at a time. Never throws; false with error() naming the file.
#pragma once

#include <cstdint>
#include <string>

#include "capture_svc/lerobot_video/dataset_video.hpp"
#include "capture_svc/lerobot_video/libav_util.hpp"

namespace egomi::lerobot_video {

class DatasetEncoder {
 public:
  DatasetEncoder() = default;
  ~DatasetEncoder();
  DatasetEncoder(const DatasetEncoder&) = delete;
  DatasetEncoder& operator=(const DatasetEncoder&) = delete;

  // Opens the encoder and the file and writes the MP4 header. width_px and height_px even.
  bool open(const std::string& path, int width_px, int height_px, int fps,
            const VideoOutputOptions& options);
  // Encodes frame (of the opened size, any pixel format; converted to yuv420p if needed)
  // as row `row`. Rows must increase by one from 0. The frame is not modified or kept.
  bool encode(const AVFrame& frame, int64_t row);
  // Drains the encoder, writes the trailer and closes the file.
  bool finish();

  const std::string& error() const { return error_; }
  const std::string& codec_name() const { return codec_name_; }
  int64_t frames() const { return frames_; }

 private:
  bool fail(const std::string& what, int averror);
  bool drain();
  void release();

  std::string path_;
  CodecPtr codec_;
  AVFormatContext* output_ = nullptr;
  AVStream* stream_ = nullptr;
  FramePtr work_;  // a reference to the caller's frame with our pts
  FramePtr yuv_;   // conversion target when the input is not yuv420p
  SwsPtr sws_;
  PacketPtr packet_;
  int width_px_ = 0;
  int height_px_ = 0;
  int64_t frames_ = 0;
  bool header_written_ = false;
  bool finished_ = false;
  std::string codec_name_;
  std::string error_;
};

}  // namespace egomi::lerobot_video
