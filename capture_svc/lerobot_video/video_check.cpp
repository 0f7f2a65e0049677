// check_dataset_video: decode everything, compare each frame's time with i/fps exactly.
#include "capture_svc/lerobot_video/video_check.hpp"

#include "capture_svc/lerobot_video/libav_util.hpp"

namespace egomi::lerobot_video {

VideoCheck check_dataset_video(const std::string& path, int64_t expected_frames, int fps,
                               const std::string& expected_codec) {
  quiet_libav_log();
  VideoCheck c;
  if (fps <= 0) {
    c.error = "check '" + path + "': fps " + std::to_string(fps) + " must be positive";
    return c;
  }
  AVFormatContext* raw = nullptr;
  int err = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (err < 0) {
    c.error = "open '" + path + "': " + av_text(err);
    return c;
  }
  InputPtr fmt(raw);
  err = avformat_find_stream_info(raw, nullptr);
  if (err < 0) {
    c.error = "stream info of '" + path + "': " + av_text(err);
    return c;
  }
  const int index = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index < 0) {
    c.error = "no video stream in '" + path + "'";
    return c;
  }
  const AVStream* st = raw->streams[index];
  c.codec_name = avcodec_get_name(st->codecpar->codec_id);
  c.width_px = st->codecpar->width;
  c.height_px = st->codecpar->height;
  c.time_base_num = st->time_base.num;
  c.time_base_den = st->time_base.den;
  const bool codec_ok = expected_codec.empty() ? (c.codec_name == "av1" || c.codec_name == "h264" ||
                                                  c.codec_name == "hevc")
                                               : c.codec_name == expected_codec;
  if (!codec_ok) {
    c.error = "'" + path + "' is " + c.codec_name + ", expected " +
              (expected_codec.empty() ? std::string("av1, h264 or hevc") : expected_codec);
    return c;
  }
  const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
  if (codec == nullptr) {
    c.error = "no decoder for " + c.codec_name + " ('" + path + "')";
    return c;
  }
  CodecPtr dec(avcodec_alloc_context3(codec));
  if (!dec || avcodec_parameters_to_context(dec.get(), st->codecpar) < 0) {
    c.error = "decoder of '" + path + "': out of memory";
    return c;
  }
  dec->thread_count = 1;
  dec->err_recognition |= AV_EF_EXPLODE;
  err = avcodec_open2(dec.get(), codec, nullptr);
  if (err < 0) {
    c.error = "open the " + c.codec_name + " decoder for '" + path + "': " + av_text(err);
    return c;
  }
  FramePtr frame = make_frame();
  PacketPtr pkt = make_packet();
  // Drains decoded frames, checking each one's time; false at the first problem.
  const auto receive = [&]() -> bool {
    for (;;) {
      const int r = avcodec_receive_frame(dec.get(), frame.get());
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return true;
      if (r < 0) {
        c.error = "decode frame " + std::to_string(c.frames) + " of '" + path + "': " + av_text(r);
        return false;
      }
      const int64_t pts = frame->best_effort_timestamp;
      av_frame_unref(frame.get());
      if (pts == AV_NOPTS_VALUE || !pts_is_index(pts, st->time_base, c.frames, fps)) {
        c.bad_frame = c.frames;
        c.bad_pts = pts;
        const double at_s =
            pts == AV_NOPTS_VALUE ? 0.0 : static_cast<double>(pts) * av_q2d(st->time_base);
        c.error =
            "frame " + std::to_string(c.frames) + " of '" + path + "' is at " +
            (pts == AV_NOPTS_VALUE
                 ? std::string("no pts")
                 : "pts " + std::to_string(pts) + " x " + std::to_string(st->time_base.num) + "/" +
                       std::to_string(st->time_base.den) + " = " + std::to_string(at_s) + " s") +
            ", expected " + std::to_string(c.frames) + "/" + std::to_string(fps) + " = " +
            std::to_string(static_cast<double>(c.frames) / fps) + " s";
        return false;
      }
      ++c.frames;
    }
  };
  bool good = true;
  while (good && (err = av_read_frame(raw, pkt.get())) >= 0) {
    if (pkt->stream_index == index) {
      const int s = avcodec_send_packet(dec.get(), pkt.get());
      if (s < 0) {
        c.error = "decode a packet after frame " + std::to_string(c.frames) + " of '" + path +
                  "': " + av_text(s);
        good = false;
      } else {
        good = receive();
      }
    }
    av_packet_unref(pkt.get());
  }
  if (!good) return c;
  if (err != AVERROR_EOF) {
    c.error = "read '" + path + "' after frame " + std::to_string(c.frames) + ": " + av_text(err);
    return c;
  }
  avcodec_send_packet(dec.get(), nullptr);
  if (!receive()) return c;
  if (c.frames != expected_frames) {
    c.error = "'" + path + "' has " + std::to_string(c.frames) + " frames, expected " +
              std::to_string(expected_frames);
    return c;
  }
  c.ok = true;
  return c;
}

}  // namespace egomi::lerobot_video
