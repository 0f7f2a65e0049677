// VideoEncoder: one camera's H.264 stream in an MP4 file, encoded as frames arrive
// (libavcodec libx264, yuv420p; libavformat's mp4 muxer). The file is a *fragmented* MP4
// (empty moov, one fragment per keyframe): it needs no seek to finish, and a file cut short
// by a crash still decodes up to its last complete fragment. Every byte goes through a
// FileWriter, so write failures (ENOSPC, EIO) are seen with their errno and the SysIo seam
// can inject them.
//
// Presentation times are in kTimeBase (1/90000 s) ticks, strictly increasing; the caller
// derives them from capture stamps (frames.csv keeps both).
//
// Threading: one thread at a time (the camera's encoder thread). Never throws after the
// constructor; failures make encode()/finish() return false with error().
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "capture_svc/recorder/file_writer.hpp"
#include "capture_svc/recorder/samples.hpp"

struct AVCodecContext;
struct AVFormatContext;
struct AVIOContext;
struct AVFrame;
struct AVPacket;
struct AVStream;
struct SwsContext;

namespace egomi::recorder {

struct EncoderOptions {
  std::string codec = "libx264";
  std::string preset = "veryfast";
  int crf = 23;
  int gop_frames = 0;     // keyframe interval; 0: one second (fps frames)
  int threads = 1;        // encoder threads per camera (several cameras share the cores)
};

class VideoEncoder {
 public:
  static constexpr int kTimeBaseDen = 90000;  // pts unit: 1/90000 s

  // Opens the encoder and writes the MP4 header into file. Throws RecorderError naming the
  // codec or libav's error text when the encoder or muxer cannot be set up. width_px and
  // height_px must be even (yuv420p).
  VideoEncoder(FileWriter file, int width_px, int height_px, double fps,
               const EncoderOptions& options);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Converts and encodes one frame of the configured size. pts in 1/90000 s, greater
  // than the previous one. False on failure (error()).
  bool encode(const uint8_t* data, std::size_t step_bytes, PixelFormat format, int64_t pts);
  // Hands written bytes to the kernel.
  bool flush();
  // Drains the encoder, writes the trailer, fsyncs and closes the file.
  bool finish();

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  uint64_t bytes() const { return file_.bytes(); }
  uint64_t packets() const { return packets_; }

 private:
  void release();
  static int write_packet(void* opaque, uint8_t* buf, int size);
  bool drain_packets();
  void fail(const std::string& what, int averror);

  FileWriter file_;
  int width_px_ = 0;
  int height_px_ = 0;
  AVCodecContext* codec_ = nullptr;
  AVFormatContext* format_ = nullptr;
  AVIOContext* io_ = nullptr;
  AVStream* stream_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
  SwsContext* sws_ = nullptr;
  uint64_t packets_ = 0;
  bool finished_ = false;
  std::string error_;
};

}  // namespace egomi::recorder
