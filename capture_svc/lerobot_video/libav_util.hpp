// Small libav helpers of the LeRobot video writer: libav's error text, move-only owners
// (std::unique_ptr with libav's free functions) for the contexts, frames and packets, and
// the exact check that a timestamp is i/fps.
//
// (capture_svc/recorder keeps its own copy of av_error_text in an anonymous namespace; a
// shared services/ helper would serve both.)
//
// Threading: pure functions and owners; any thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

namespace egomi::lerobot_video {

// av_strerror's text of a negative AVERROR code.
std::string av_text(int averror);

// Sets libav's log level to errors only and SVT-AV1's to errors (SVT_LOG=1 unless set),
// once per process (our errors carry the text).
void quiet_libav_log();

struct FrameFree {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFree {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct CodecFree {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct InputFree {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
struct SwsFree {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

using FramePtr = std::unique_ptr<AVFrame, FrameFree>;
using PacketPtr = std::unique_ptr<AVPacket, PacketFree>;
using CodecPtr = std::unique_ptr<AVCodecContext, CodecFree>;
using InputPtr = std::unique_ptr<AVFormatContext, InputFree>;
using SwsPtr = std::unique_ptr<SwsContext, SwsFree>;

// Allocated frame/packet (never null: aborts on out-of-memory, a broken invariant).
FramePtr make_frame();
PacketPtr make_packet();

// Exactly pts * time_base == index / fps, in integers (no floating point).
bool pts_is_index(int64_t pts, AVRational time_base, int64_t index, int fps);

}  // namespace egomi::lerobot_video
