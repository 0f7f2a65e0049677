// Fixtures of the LeRobot video tests: a fresh temporary folder, source videos written by
// the recorder's own VideoEncoder (fragmented MP4, x264 veryfast with B-frames, pts in
// 1/90000 s) whose frames carry their index as a pattern of black and white blocks (so a
// dataset row's source frame is recognisable after lossy coding), and read-backs: the
// index each decoded frame shows, the packet payloads in decode order.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "capture_svc/lerobot_video/libav_util.hpp"
#include "capture_svc/lerobot_video/source_decoder.hpp"
#include "capture_svc/recorder/file_writer.hpp"
#include "capture_svc/recorder/video_encoder.hpp"

#include "tests/support/temp_dir.hpp"

namespace egomi::lerobot_video::test {

using egomi::testing::TempDir;

inline constexpr int kBlockPx = 16;
inline constexpr int kBits = 8;  // indices 0..255

// Frame `index` as RGB: a grey textured background, the index's 8 bits as white (1) or
// black (0) 16x16 blocks along the top row.
inline std::vector<uint8_t> pattern_rgb(int w, int h, int index) {
  std::vector<uint8_t> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = px.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                                static_cast<std::size_t>(x)) *
                                   3;
      uint8_t v = static_cast<uint8_t>(96 + ((x + y + index * 3) % 32));
      if (y < kBlockPx && x / kBlockPx < kBits) v = ((index >> (x / kBlockPx)) & 1) != 0 ? 255 : 0;
      p[0] = v;
      p[1] = v;
      p[2] = v;
    }
  }
  return px;
}

inline std::vector<uint8_t> solid_rgb(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  std::vector<uint8_t> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < px.size(); i += 3) {
    px[i] = r;
    px[i + 1] = g;
    px[i + 2] = b;
  }
  return px;
}

// A raw-episode camera video: frames[i] = frame_of(i), pts_90k(i) in 1/90000 s.
inline void write_source(
    const std::string& path, int w, int h, int frames,
    const std::function<std::vector<uint8_t>(int)>& frame_of,
    const std::function<int64_t(int)>& pts_90k = [](int i) { return int64_t{i} * 3000; }) {
  recorder::VideoEncoder enc(recorder::FileWriter::create(path, nullptr), w, h, 30.0,
                             recorder::EncoderOptions{});
  for (int i = 0; i < frames; ++i) {
    const auto px = frame_of(i);
    ASSERT_TRUE(enc.encode(px.data(), static_cast<std::size_t>(w) * 3, recorder::PixelFormat::kRgb8,
                           pts_90k(i)))
        << enc.error();
  }
  ASSERT_TRUE(enc.finish()) << enc.error();
}

inline void write_pattern_source(const std::string& path, int w, int h, int frames) {
  write_source(path, w, h, frames, [&](int i) { return pattern_rgb(w, h, i); });
}

// The index each decoded frame of path shows (luma of each bit block's centre), in
// presentation order.
inline std::vector<int> shown_indices(const std::string& path) {
  std::vector<int> out;
  SourceDecoder dec;
  if (!dec.open(path)) {
    ADD_FAILURE() << dec.error();
    return out;
  }
  FramePtr frame = make_frame();
  int got = 0;
  while ((got = dec.next(frame.get())) == 1) {
    int index = 0;
    for (int bit = 0; bit < kBits; ++bit) {
      int sum = 0;
      for (int y = 4; y < 12; ++y) {
        for (int x = 4; x < 12; ++x)
          sum += frame->data[0][y * frame->linesize[0] + bit * kBlockPx + x];
      }
      if (sum / 64 > 128) index |= 1 << bit;
    }
    out.push_back(index);
  }
  if (got < 0) ADD_FAILURE() << dec.error();
  return out;
}

// The video stream's packet payloads in file (decode) order.
inline std::vector<std::string> packet_payloads(const std::string& path) {
  std::vector<std::string> out;
  AVFormatContext* raw = nullptr;
  if (avformat_open_input(&raw, path.c_str(), nullptr, nullptr) < 0) {
    ADD_FAILURE() << "cannot open " << path;
    return out;
  }
  InputPtr fmt(raw);
  avformat_find_stream_info(raw, nullptr);
  const int index = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  PacketPtr pkt = make_packet();
  while (av_read_frame(raw, pkt.get()) >= 0) {
    if (pkt->stream_index == index)
      out.emplace_back(reinterpret_cast<const char*>(pkt->data),
                       static_cast<std::size_t>(pkt->size));
    av_packet_unref(pkt.get());
  }
  return out;
}

struct PacketTime {
  int64_t pts = 0;
  int64_t dts = 0;
};

// The video stream's packet times in file order, in the stream's time base.
inline std::vector<PacketTime> packet_times(const std::string& path) {
  std::vector<PacketTime> out;
  AVFormatContext* raw = nullptr;
  if (avformat_open_input(&raw, path.c_str(), nullptr, nullptr) < 0) {
    ADD_FAILURE() << "cannot open " << path;
    return out;
  }
  InputPtr fmt(raw);
  avformat_find_stream_info(raw, nullptr);
  const int index = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  PacketPtr pkt = make_packet();
  while (av_read_frame(raw, pkt.get()) >= 0) {
    if (pkt->stream_index == index) out.push_back({pkt->pts, pkt->dts});
    av_packet_unref(pkt.get());
  }
  return out;
}

inline bool exists(const std::string& path) { return std::filesystem::exists(path); }

}  // namespace egomi::lerobot_video::test
