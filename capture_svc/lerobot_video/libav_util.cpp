// libav helpers: error text, log level, allocation, the exact pts check.
#include "capture_svc/lerobot_video/libav_util.hpp"

extern "C" {
#include <libavutil/error.h>
#include <libavutil/log.h>
}

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace egomi::lerobot_video {

std::string av_text(int averror) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(averror, buf, sizeof buf);
  return buf;
}

void quiet_libav_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    av_log_set_level(AV_LOG_ERROR);
    // SVT-AV1 prints its configuration banner at info level unless told otherwise; keep a
    // level the caller has set.
    ::setenv("SVT_LOG", "1", 0);
  });
}

FramePtr make_frame() {
  AVFrame* f = av_frame_alloc();
  if (f == nullptr) {
    std::fputs("lerobot_video: out of memory (av_frame_alloc)\n", stderr);
    std::abort();
  }
  return FramePtr(f);
}

PacketPtr make_packet() {
  AVPacket* p = av_packet_alloc();
  if (p == nullptr) {
    std::fputs("lerobot_video: out of memory (av_packet_alloc)\n", stderr);
    std::abort();
  }
  return PacketPtr(p);
}

bool pts_is_index(int64_t pts, AVRational time_base, int64_t index, int fps) {
  // pts * num / den == index / fps  <=>  pts * num * fps == index * den (128-bit, no overflow).
  __extension__ using Wide = __int128;
  const Wide lhs = static_cast<Wide>(pts) * time_base.num * fps;
  const Wide rhs = static_cast<Wide>(index) * time_base.den;
  return lhs == rhs;
}

}  // namespace egomi::lerobot_video
