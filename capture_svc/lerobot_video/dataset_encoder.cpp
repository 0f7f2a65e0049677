// DatasetEncoder: libavcodec encoder (libsvtav1 / libx264) into libavformat's mp4 muxer.
#include "capture_svc/lerobot_video/dataset_encoder.hpp"

extern "C" {
#include <libavutil/opt.h>
}

namespace egomi::lerobot_video {

std::string encoder_name(VideoCodec codec) {
  return codec == VideoCodec::kAv1 ? "libsvtav1" : "libx264";
}

int effective_crf(const VideoOutputOptions& options) {
  if (options.crf >= 0) return options.crf;
  return options.codec == VideoCodec::kAv1 ? 30 : 23;
}

std::string effective_preset(const VideoOutputOptions& options) {
  if (!options.preset.empty()) return options.preset;
  return options.codec == VideoCodec::kAv1 ? "12" : "veryfast";
}

DatasetEncoder::~DatasetEncoder() { release(); }

void DatasetEncoder::release() {
  if (output_ != nullptr) {
    if (output_->pb != nullptr) avio_closep(&output_->pb);
    avformat_free_context(output_);
    output_ = nullptr;
  }
  codec_.reset();
}

bool DatasetEncoder::fail(const std::string& what, int averror) {
  if (error_.empty())
    error_ = what + " '" + path_ + "'" + (averror < 0 ? ": " + av_text(averror) : "");
  return false;
}

bool DatasetEncoder::open(const std::string& path, int width_px, int height_px, int fps,
                          const VideoOutputOptions& options) {
  quiet_libav_log();
  path_ = path;
  width_px_ = width_px;
  height_px_ = height_px;
  const std::string name = encoder_name(options.codec);
  if (width_px <= 0 || height_px <= 0 || width_px % 2 != 0 || height_px % 2 != 0) {
    return fail("size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                    " must be positive and even (yuv420p) for",
                0);
  }
  if (fps <= 0) return fail("fps " + std::to_string(fps) + " must be positive for", 0);
  if (options.gop_frames <= 0)
    return fail("gop_frames " + std::to_string(options.gop_frames) + " must be positive for", 0);
  const AVCodec* codec = avcodec_find_encoder_by_name(name.c_str());
  if (codec == nullptr) return fail("encoder '" + name + "' not available in libavcodec for", 0);
  codec_.reset(avcodec_alloc_context3(codec));
  if (!codec_) return fail("out of memory opening", 0);
  codec_name_ = avcodec_get_name(codec->id);
  AVCodecContext* c = codec_.get();
  c->width = width_px;
  c->height = height_px;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = AVRational{1, fps};
  c->framerate = AVRational{fps, 1};
  c->gop_size = options.gop_frames;
  c->thread_count = options.threads;
  const std::string preset = effective_preset(options);
  const std::string crf = std::to_string(effective_crf(options));
  int err = av_opt_set(c->priv_data, "preset", preset.c_str(), 0);
  if (err < 0) return fail(name + " preset '" + preset + "' for", err);
  err = av_opt_set(c->priv_data, "crf", crf.c_str(), 0);
  if (err < 0) return fail(name + " crf " + crf + " for", err);
  if (options.codec == VideoCodec::kAv1) {
    // SVT-AV1 sizes its thread pool from the logical processors it may use.
    const std::string params = "lp=" + std::to_string(options.threads);
    av_opt_set(c->priv_data, "svtav1-params", params.c_str(), 0);
  }

  err = avformat_alloc_output_context2(&output_, nullptr, "mp4", path.c_str());
  if (err < 0 || output_ == nullptr) return fail("mp4 muxer for", err);
  if ((output_->oformat->flags & AVFMT_GLOBALHEADER) != 0) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  err = avcodec_open2(c, codec, nullptr);
  if (err < 0)
    return fail("open " + name + " (" + std::to_string(width_px) + "x" + std::to_string(height_px) +
                    ") for",
                err);
  stream_ = avformat_new_stream(output_, nullptr);
  if (stream_ == nullptr) return fail("out of memory opening", 0);
  stream_->time_base = c->time_base;
  stream_->avg_frame_rate = c->framerate;
  err = avcodec_parameters_from_context(stream_->codecpar, c);
  if (err < 0) return fail("stream parameters of", err);
  err = avio_open(&output_->pb, path.c_str(), AVIO_FLAG_WRITE);
  if (err < 0) return fail("create", err);
  err = avformat_write_header(output_, nullptr);
  if (err < 0) return fail("mp4 header of", err);
  header_written_ = true;
  work_ = make_frame();
  packet_ = make_packet();
  return true;
}

bool DatasetEncoder::drain() {
  for (;;) {
    const int err = avcodec_receive_packet(codec_.get(), packet_.get());
    if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return true;
    if (err < 0) return fail("encode (after row " + std::to_string(frames_) + ") of", err);
    av_packet_rescale_ts(packet_.get(), codec_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    const int werr = av_interleaved_write_frame(output_, packet_.get());
    av_packet_unref(packet_.get());
    if (werr < 0) return fail("write", werr);
  }
}

bool DatasetEncoder::encode(const AVFrame& frame, int64_t row) {
  if (!error_.empty() || !header_written_ || finished_) return false;
  if (frame.width != width_px_ || frame.height != height_px_) {
    return fail("row " + std::to_string(row) + ": frame size " + std::to_string(frame.width) + "x" +
                    std::to_string(frame.height) + " differs from the video's " +
                    std::to_string(width_px_) + "x" + std::to_string(height_px_) + " in",
                0);
  }
  int err = 0;
  if (frame.format == AV_PIX_FMT_YUV420P) {
    err = av_frame_ref(work_.get(), &frame);
    if (err < 0) return fail("frame reference for", err);
  } else {
    if (!yuv_) {
      yuv_ = make_frame();
      yuv_->format = AV_PIX_FMT_YUV420P;
      yuv_->width = width_px_;
      yuv_->height = height_px_;
      err = av_frame_get_buffer(yuv_.get(), 0);
      if (err < 0) return fail("frame buffer for", err);
    }
    err = av_frame_make_writable(yuv_.get());
    if (err < 0) return fail("frame buffer for", err);
    sws_.reset(sws_getCachedContext(sws_.release(), width_px_, height_px_,
                                    static_cast<AVPixelFormat>(frame.format), width_px_, height_px_,
                                    AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr));
    if (!sws_)
      return fail(
          "no conversion from pixel format " + std::to_string(frame.format) + " to yuv420p for", 0);
    sws_scale(sws_.get(), frame.data, frame.linesize, 0, height_px_, yuv_->data, yuv_->linesize);
    err = av_frame_ref(work_.get(), yuv_.get());
    if (err < 0) return fail("frame reference for", err);
  }
  // The decoder's picture type would force the encoder's frame types; let it choose.
  work_->pict_type = AV_PICTURE_TYPE_NONE;
  work_->key_frame = 0;
  work_->pts = row;
  err = avcodec_send_frame(codec_.get(), work_.get());
  av_frame_unref(work_.get());
  if (err < 0) return fail("encode row " + std::to_string(row) + " of", err);
  ++frames_;
  return drain();
}

bool DatasetEncoder::finish() {
  if (finished_) return error_.empty();
  finished_ = true;
  if (!error_.empty() || !header_written_) {
    release();
    return false;
  }
  const int err = avcodec_send_frame(codec_.get(), nullptr);
  if (err < 0 && err != AVERROR_EOF) fail("flush the encoder of", err);
  if (error_.empty()) drain();
  if (error_.empty()) {
    const int terr = av_write_trailer(output_);
    if (terr < 0) fail("mp4 trailer of", terr);
  }
  if (output_ != nullptr && output_->pb != nullptr) {
    const int cerr = avio_closep(&output_->pb);
    if (cerr < 0) fail("close", cerr);
  }
  release();
  return error_.empty();
}

}  // namespace egomi::lerobot_video
