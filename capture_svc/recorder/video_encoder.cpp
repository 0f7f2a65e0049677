// VideoEncoder: libx264 through libavcodec into a fragmented MP4 over a FileWriter.
#include "capture_svc/recorder/video_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/mem.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cerrno>
#include <mutex>

#include "capture_svc/recorder/recorder_error.hpp"

namespace egomi::recorder {
namespace {

std::string av_error_text(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

AVPixelFormat av_format(PixelFormat f) {
  switch (f) {
    case PixelFormat::kRgb8: return AV_PIX_FMT_RGB24;
    case PixelFormat::kBgr8: return AV_PIX_FMT_BGR24;
    case PixelFormat::kMono8: return AV_PIX_FMT_GRAY8;
  }
  return AV_PIX_FMT_RGB24;
}

constexpr int kIoBufferBytes = 64 * 1024;

}  // namespace

VideoEncoder::VideoEncoder(FileWriter file, int width_px, int height_px, double fps,
                           const EncoderOptions& options)
    : file_(std::move(file)), width_px_(width_px), height_px_(height_px) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { av_log_set_level(AV_LOG_ERROR); });
  // Frees whatever was set up when a step below throws (the destructor does not run then).
  struct Cleanup {
    VideoEncoder* self;
    bool armed = true;
    ~Cleanup() {
      if (armed) self->release();
    }
  };
  if (width_px <= 0 || height_px <= 0 || width_px % 2 != 0 || height_px % 2 != 0) {
    throw RecorderError("video encoder: size " + std::to_string(width_px) + "x" +
                        std::to_string(height_px) + " must be positive and even (yuv420p)");
  }
  const AVCodec* codec = avcodec_find_encoder_by_name(options.codec.c_str());
  if (codec == nullptr) throw RecorderError("video encoder: codec '" + options.codec + "' not available in libavcodec");
  Cleanup cleanup{this};
  codec_ = avcodec_alloc_context3(codec);
  if (codec_ == nullptr) throw RecorderError("video encoder: out of memory");
  codec_->width = width_px;
  codec_->height = height_px;
  codec_->pix_fmt = AV_PIX_FMT_YUV420P;
  codec_->time_base = AVRational{1, kTimeBaseDen};
  codec_->framerate = av_d2q(fps, 100000);
  codec_->gop_size = options.gop_frames > 0 ? options.gop_frames : std::max(1, static_cast<int>(fps + 0.5));
  codec_->thread_count = options.threads;
  av_opt_set(codec_->priv_data, "preset", options.preset.c_str(), 0);
  av_opt_set(codec_->priv_data, "crf", std::to_string(options.crf).c_str(), 0);

  int err = avformat_alloc_output_context2(&format_, nullptr, "mp4", nullptr);
  if (err < 0 || format_ == nullptr) throw RecorderError("video encoder: mp4 muxer: " + av_error_text(err));
  if ((format_->oformat->flags & AVFMT_GLOBALHEADER) != 0) codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  err = avcodec_open2(codec_, codec, nullptr);
  if (err < 0) throw RecorderError("video encoder: open " + options.codec + ": " + av_error_text(err));

  auto* io_buffer = static_cast<unsigned char*>(av_malloc(kIoBufferBytes));
  if (io_buffer == nullptr) throw RecorderError("video encoder: out of memory");
  io_ = avio_alloc_context(io_buffer, kIoBufferBytes, 1, this, nullptr, &VideoEncoder::write_packet, nullptr);
  if (io_ == nullptr) {
    av_free(io_buffer);
    throw RecorderError("video encoder: out of memory");
  }
  format_->pb = io_;
  format_->flags |= AVFMT_FLAG_CUSTOM_IO;
  stream_ = avformat_new_stream(format_, nullptr);
  if (stream_ == nullptr) throw RecorderError("video encoder: out of memory");
  stream_->time_base = codec_->time_base;
  stream_->avg_frame_rate = codec_->framerate;
  err = avcodec_parameters_from_context(stream_->codecpar, codec_);
  if (err < 0) throw RecorderError("video encoder: stream parameters: " + av_error_text(err));
  AVDictionary* mux_options = nullptr;
  av_dict_set(&mux_options, "movflags", "frag_keyframe+empty_moov+default_base_moof", 0);
  err = avformat_write_header(format_, &mux_options);
  av_dict_free(&mux_options);
  if (err < 0) {
    throw RecorderError("video encoder: mp4 header to '" + file_.path() + "': " +
                        (file_.ok() ? av_error_text(err) : file_.error()));
  }
  frame_ = av_frame_alloc();
  packet_ = av_packet_alloc();
  if (frame_ == nullptr || packet_ == nullptr) throw RecorderError("video encoder: out of memory");
  frame_->format = AV_PIX_FMT_YUV420P;
  frame_->width = width_px;
  frame_->height = height_px;
  err = av_frame_get_buffer(frame_, 0);
  if (err < 0) throw RecorderError("video encoder: frame buffer: " + av_error_text(err));
  cleanup.armed = false;
}

VideoEncoder::~VideoEncoder() { release(); }

void VideoEncoder::release() {
  sws_freeContext(sws_);
  sws_ = nullptr;
  av_packet_free(&packet_);
  av_frame_free(&frame_);
  avcodec_free_context(&codec_);
  if (format_ != nullptr) {
    avformat_free_context(format_);
    format_ = nullptr;
  }
  if (io_ != nullptr) {
    av_freep(&io_->buffer);
    avio_context_free(&io_);
  }
}

int VideoEncoder::write_packet(void* opaque, uint8_t* buf, int size) {
  auto* self = static_cast<VideoEncoder*>(opaque);
  if (!self->file_.append(buf, static_cast<std::size_t>(size))) {
    return AVERROR(self->file_.error_errno() != 0 ? self->file_.error_errno() : EIO);
  }
  return size;
}

void VideoEncoder::fail(const std::string& what, int averror) {
  if (!error_.empty()) return;
  // A failed write carries the file's own message (path and errno text).
  error_ = file_.ok() ? what + " '" + file_.path() + "': " + av_error_text(averror) : file_.error();
}

bool VideoEncoder::drain_packets() {
  for (;;) {
    const int err = avcodec_receive_packet(codec_, packet_);
    if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return true;
    if (err < 0) {
      fail("encode", err);
      return false;
    }
    av_packet_rescale_ts(packet_, codec_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    const int werr = av_write_frame(format_, packet_);
    av_packet_unref(packet_);
    if (werr < 0 || !file_.ok()) {
      fail("write video", werr);
      return false;
    }
    ++packets_;
  }
}

bool VideoEncoder::encode(const uint8_t* data, std::size_t step_bytes, PixelFormat format, int64_t pts) {
  if (!ok() || finished_) return false;
  sws_ = sws_getCachedContext(sws_, width_px_, height_px_, av_format(format), width_px_, height_px_,
                              AV_PIX_FMT_YUV420P, SWS_FAST_BILINEAR, nullptr, nullptr, nullptr);
  if (sws_ == nullptr) {
    fail("pixel conversion", AVERROR(EINVAL));
    return false;
  }
  int err = av_frame_make_writable(frame_);
  if (err < 0) {
    fail("frame buffer", err);
    return false;
  }
  const uint8_t* src[1] = {data};
  const int src_stride[1] = {static_cast<int>(step_bytes)};
  sws_scale(sws_, src, src_stride, 0, height_px_, frame_->data, frame_->linesize);
  frame_->pts = pts;
  err = avcodec_send_frame(codec_, frame_);
  if (err < 0) {
    fail("encode", err);
    return false;
  }
  return drain_packets();
}

bool VideoEncoder::flush() {
  if (!ok()) return false;
  avio_flush(io_);
  if (!file_.flush()) {
    fail("write video", AVERROR(EIO));
    return false;
  }
  return true;
}

bool VideoEncoder::finish() {
  if (finished_) return ok();
  finished_ = true;
  if (!ok()) {
    file_.close();
    return false;
  }
  int err = avcodec_send_frame(codec_, nullptr);
  if (err < 0) fail("encode (flush)", err);
  if (ok()) drain_packets();
  if (ok()) {
    err = av_write_trailer(format_);
    if (err < 0 || !file_.ok()) fail("mp4 trailer", err);
  }
  if (ok()) {
    avio_flush(io_);
    if (!file_.sync()) fail("fsync video", AVERROR(EIO));
  }
  if (!file_.close() && ok()) fail("close video", AVERROR(EIO));
  return ok();
}

}  // namespace egomi::recorder
