// SourceDecoder: the frames of a raw episode's camera MP4, decoded in decode order (the
// order of frames.csv rows), one at a time. Bitstream errors are errors (AV_EF_EXPLODE),
// not concealed, so a damaged recording is reported rather than silently smeared.
//
// Threading: one thread at a time. Never throws; failures return false / -1 with error()
// naming the file and the frame.
#pragma once

#include <cstdint>
#include <string>

#include "capture_svc/lerobot_video/libav_util.hpp"

namespace egomi::lerobot_video {

class SourceDecoder {
 public:
  // Opens path and its best video stream's decoder (threads: decoder threads).
  bool open(const std::string& path, int threads = 1);
  // Decodes the next frame into frame (replacing what it held): 1 a frame, 0 the end of
  // the stream, -1 an error (error()).
  int next(AVFrame* frame);

  int64_t frames_decoded() const { return frames_; }
  const std::string& error() const { return error_; }
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  const std::string& codec_name() const { return codec_name_; }

 private:
  int fail(const std::string& what, int averror);
  bool refuse(const std::string& what, int averror);

  std::string path_;
  InputPtr input_;
  CodecPtr codec_;
  PacketPtr packet_;
  int stream_ = -1;
  bool draining_ = false;
  int64_t frames_ = 0;
  int64_t packets_ = 0;
  int width_px_ = 0;
  int height_px_ = 0;
  std::string codec_name_;
  std::string error_;
};

}  // namespace egomi::lerobot_video
