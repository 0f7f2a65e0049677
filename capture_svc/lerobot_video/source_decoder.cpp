// SourceDecoder: libavformat demuxing and libavcodec decoding of one video stream.
#include "capture_svc/lerobot_video/source_decoder.hpp"

namespace egomi::lerobot_video {

int SourceDecoder::fail(const std::string& what, int averror) {
  if (error_.empty()) error_ = what + (averror < 0 ? ": " + av_text(averror) : "");
  return -1;
}

bool SourceDecoder::refuse(const std::string& what, int averror) {
  fail(what, averror);
  return false;
}

bool SourceDecoder::open(const std::string& path, int threads) {
  quiet_libav_log();
  path_ = path;
  AVFormatContext* fmt = nullptr;
  int err = avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (err < 0) return refuse("open '" + path + "'", err);
  input_.reset(fmt);
  err = avformat_find_stream_info(fmt, nullptr);
  if (err < 0) return refuse("stream info of '" + path + "'", err);
  stream_ = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream_ < 0) return refuse("no video stream in '" + path + "'", 0);
  const AVCodecParameters* par = fmt->streams[stream_]->codecpar;
  const AVCodec* codec = avcodec_find_decoder(par->codec_id);
  if (codec == nullptr) {
    return refuse("no decoder for codec '" + std::string(avcodec_get_name(par->codec_id)) +
                      "' of '" + path + "'",
                  0);
  }
  codec_name_ = avcodec_get_name(par->codec_id);
  codec_.reset(avcodec_alloc_context3(codec));
  if (!codec_) return refuse("decoder of '" + path + "': out of memory", 0);
  err = avcodec_parameters_to_context(codec_.get(), par);
  if (err < 0) return refuse("decoder parameters of '" + path + "'", err);
  codec_->thread_count = threads;
  codec_->err_recognition |= AV_EF_EXPLODE;
  err = avcodec_open2(codec_.get(), codec, nullptr);
  if (err < 0) return refuse("open the " + codec_name_ + " decoder of '" + path + "'", err);
  width_px_ = par->width;
  height_px_ = par->height;
  packet_ = make_packet();
  return true;
}

int SourceDecoder::next(AVFrame* frame) {
  if (!error_.empty()) return -1;
  if (!codec_) return fail("decoder not open", 0);
  for (;;) {
    int err = avcodec_receive_frame(codec_.get(), frame);
    if (err == 0) {
      if (frame->decode_error_flags != 0 || (frame->flags & AV_FRAME_FLAG_CORRUPT) != 0) {
        return fail(
            "decode frame " + std::to_string(frames_) + " of '" + path_ + "': corrupt frame", 0);
      }
      ++frames_;
      return 1;
    }
    if (err == AVERROR_EOF) return 0;
    if (err != AVERROR(EAGAIN))
      return fail("decode frame " + std::to_string(frames_) + " of '" + path_ + "'", err);
    if (draining_) return 0;
    for (;;) {
      err = av_read_frame(input_.get(), packet_.get());
      if (err == AVERROR_EOF) {
        draining_ = true;
        err = avcodec_send_packet(codec_.get(), nullptr);
        if (err < 0 && err != AVERROR_EOF) return fail("drain the decoder of '" + path_ + "'", err);
        break;
      }
      if (err < 0) {
        return fail("read '" + path_ + "' after " + std::to_string(frames_) + " decoded frames",
                    err);
      }
      if (packet_->stream_index != stream_) {
        av_packet_unref(packet_.get());
        continue;
      }
      const bool corrupt = (packet_->flags & AV_PKT_FLAG_CORRUPT) != 0;
      err = corrupt ? AVERROR_INVALIDDATA : avcodec_send_packet(codec_.get(), packet_.get());
      av_packet_unref(packet_.get());
      if (err < 0) {
        return fail("decode packet " + std::to_string(packets_) + " (after " +
                        std::to_string(frames_) + " decoded frames) of '" + path_ + "'",
                    err);
      }
      ++packets_;
      break;
    }
  }
}

}  // namespace egomi::lerobot_video
