// probe_video: open, find the video stream, decode every packet.
#include "capture_svc/recorder/video_probe.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
}

namespace egomi::recorder {
namespace {

std::string av_text(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

}  // namespace

VideoProbe probe_video(const std::string& path) {
  VideoProbe p;
  AVFormatContext* fmt = nullptr;
  int err = avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (err < 0) {
    p.error = "open '" + path + "': " + av_text(err);
    return p;
  }
  AVCodecContext* dec = nullptr;
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  bool first = true;
  const auto receive = [&]() -> int {
    for (;;) {
      const int r = avcodec_receive_frame(dec, frame);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return 0;
      if (r < 0) return r;
      const int64_t pts = frame->best_effort_timestamp;
      if (first) p.first_pts = pts;
      first = false;
      p.last_pts = pts;
      ++p.frames;
      av_frame_unref(frame);
    }
  };
  do {
    err = avformat_find_stream_info(fmt, nullptr);
    if (err < 0) {
      p.error = "stream info of '" + path + "': " + av_text(err);
      break;
    }
    const int index = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (index < 0) {
      p.error = "no video stream in '" + path + "'";
      break;
    }
    const AVStream* st = fmt->streams[index];
    const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
    if (codec == nullptr) {
      p.error = "no decoder for the stream of '" + path + "'";
      break;
    }
    p.codec = codec->name;
    p.width_px = st->codecpar->width;
    p.height_px = st->codecpar->height;
    p.time_base_num = st->time_base.num;
    p.time_base_den = st->time_base.den;
    dec = avcodec_alloc_context3(codec);
    avcodec_parameters_to_context(dec, st->codecpar);
    err = avcodec_open2(dec, codec, nullptr);
    if (err < 0) {
      p.error = "open decoder: " + av_text(err);
      break;
    }
    bool failed = false;
    while ((err = av_read_frame(fmt, pkt)) >= 0) {
      if (pkt->stream_index == index) {
        if (avcodec_send_packet(dec, pkt) < 0 || receive() < 0) {
          p.error = "decode error in '" + path + "'";
          failed = true;
        }
      }
      av_packet_unref(pkt);
      if (failed) break;
    }
    if (failed) break;
    avcodec_send_packet(dec, nullptr);
    if (receive() < 0) {
      p.error = "decode error at the end of '" + path + "'";
      break;
    }
    p.ok = true;
  } while (false);
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  avformat_close_input(&fmt);
  return p;
}

}  // namespace egomi::recorder
