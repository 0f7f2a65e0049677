// Demux-only packet count of a recorded video.
#include "capture_svc/convert/video_index.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include "capture_svc/lerobot_video/libav_util.hpp"

namespace egomi::convert {
using lerobot_video::av_text;

VideoIndex index_video(const std::string& path) {
  lerobot_video::quiet_libav_log();
  VideoIndex r;
  AVFormatContext* fmt = nullptr;
  int err = avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (err < 0) {
    r.error = path + ": cannot open: " + av_text(err);
    return r;
  }
  if ((err = avformat_find_stream_info(fmt, nullptr)) < 0) {
    r.error = path + ": no stream information: " + av_text(err);
    avformat_close_input(&fmt);
    return r;
  }
  const int stream = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream < 0) {
    r.error = path + ": no video stream";
    avformat_close_input(&fmt);
    return r;
  }
  const AVCodecParameters* par = fmt->streams[stream]->codecpar;
  r.codec = avcodec_get_name(par->codec_id);
  r.width_px = par->width;
  r.height_px = par->height;
  AVPacket* pkt = av_packet_alloc();
  while ((err = av_read_frame(fmt, pkt)) >= 0) {
    if (pkt->stream_index == stream) {
      if (pkt->flags & AV_PKT_FLAG_CORRUPT) r.read_error = true;
      ++r.packets;
    }
    av_packet_unref(pkt);
  }
  if (err != AVERROR_EOF) r.read_error = true;
  av_packet_free(&pkt);
  avformat_close_input(&fmt);
  r.ok = true;
  return r;
}

}  // namespace egomi::convert
