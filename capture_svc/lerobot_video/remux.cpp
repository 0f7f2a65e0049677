// Remux: scan the packets, then copy them with pts on the 1/fps grid; stats from keyframes.
#include "capture_svc/lerobot_video/remux.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "capture_svc/lerobot_video/image_stats.hpp"
#include "capture_svc/lerobot_video/libav_util.hpp"

extern "C" {
#include <libavutil/pixdesc.h>
}

namespace egomi::lerobot_video {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Input {
  InputPtr fmt;
  int stream = -1;
  std::string error;
};

Input open_input(const std::string& path) {
  Input in;
  AVFormatContext* fmt = nullptr;
  int err = avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (err < 0) {
    in.error = "open '" + path + "': " + av_text(err);
    return in;
  }
  in.fmt.reset(fmt);
  err = avformat_find_stream_info(fmt, nullptr);
  if (err < 0) {
    in.error = "stream info of '" + path + "': " + av_text(err);
    return in;
  }
  in.stream = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (in.stream < 0) in.error = "no video stream in '" + path + "'";
  return in;
}

// Keyframes to decode for stats: all of them, or LeRobot's sample count evenly among them.
std::vector<int64_t> stats_keyframes(const SourceScan& scan) {
  const auto wanted = static_cast<int64_t>(lerobot_sample_indices(scan.packets()).size());
  const auto k = static_cast<int64_t>(scan.keyframes.size());
  if (k <= wanted) return scan.keyframes;
  std::vector<int64_t> out;
  for (int64_t i = 0; i < wanted; ++i) {
    const double x = wanted == 1 ? 0.0
                                 : static_cast<double>(i) * static_cast<double>(k - 1) /
                                       static_cast<double>(wanted - 1);
    out.push_back(scan.keyframes[static_cast<std::size_t>(std::nearbyint(x))]);
  }
  return out;
}

}  // namespace

SourceScan scan_source(const std::string& path) {
  quiet_libav_log();
  SourceScan scan;
  Input in = open_input(path);
  if (!in.error.empty()) {
    scan.error = in.error;
    return scan;
  }
  const AVCodecParameters* par = in.fmt->streams[in.stream]->codecpar;
  scan.codec_name = avcodec_get_name(par->codec_id);
  scan.width_px = par->width;
  scan.height_px = par->height;
  std::vector<int64_t> pts;
  PacketPtr pkt = make_packet();
  int err = 0;
  while ((err = av_read_frame(in.fmt.get(), pkt.get())) >= 0) {
    if (pkt->stream_index == in.stream) {
      if (pkt->pts == AV_NOPTS_VALUE) {
        scan.error = "packet " + std::to_string(pts.size()) + " of '" + path + "' has no pts";
        return scan;
      }
      if ((pkt->flags & AV_PKT_FLAG_CORRUPT) != 0) {
        scan.error = "packet " + std::to_string(pts.size()) + " of '" + path + "' is cut short";
        return scan;
      }
      if ((pkt->flags & AV_PKT_FLAG_KEY) != 0)
        scan.keyframes.push_back(static_cast<int64_t>(pts.size()));
      pts.push_back(pkt->pts);
    }
    av_packet_unref(pkt.get());
  }
  if (err != AVERROR_EOF) {
    scan.error =
        "read '" + path + "' after packet " + std::to_string(pts.size()) + ": " + av_text(err);
    return scan;
  }
  std::vector<int64_t> order(pts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int64_t a, int64_t b) {
    return pts[static_cast<std::size_t>(a)] < pts[static_cast<std::size_t>(b)];
  });
  scan.display_index.assign(pts.size(), 0);
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    scan.display_index[static_cast<std::size_t>(order[rank])] = static_cast<int64_t>(rank);
  }
  for (std::size_t k = 0; k < pts.size(); ++k) {
    scan.reorder_delay =
        std::max(scan.reorder_delay, static_cast<int64_t>(k) - scan.display_index[k]);
  }
  scan.ok = true;
  return scan;
}

VideoResult remux_to(const std::string& source, const SourceScan& scan, int fps,
                     const std::string& out_path) {
  VideoResult r;
  r.remuxed = true;
  const auto t_start = Clock::now();
  Input in = open_input(source);
  if (!in.error.empty()) {
    r.error = in.error;
    return r;
  }
  const AVStream* in_stream = in.fmt->streams[in.stream];
  AVFormatContext* out = nullptr;
  int err = avformat_alloc_output_context2(&out, nullptr, "mp4", out_path.c_str());
  if (err < 0 || out == nullptr) {
    r.error = "mp4 muxer for '" + out_path + "': " + av_text(err);
    return r;
  }
  struct OutputFree {
    AVFormatContext* f;
    ~OutputFree() {
      if (f->pb != nullptr) avio_closep(&f->pb);
      avformat_free_context(f);
    }
  } out_owner{out};
  AVStream* st = avformat_new_stream(out, nullptr);
  if (st == nullptr || avcodec_parameters_copy(st->codecpar, in_stream->codecpar) < 0) {
    r.error = "stream parameters for '" + out_path + "': out of memory";
    return r;
  }
  st->codecpar->codec_tag = 0;
  st->time_base = AVRational{1, fps};
  st->avg_frame_rate = AVRational{fps, 1};
  err = avio_open(&out->pb, out_path.c_str(), AVIO_FLAG_WRITE);
  if (err >= 0) err = avformat_write_header(out, nullptr);
  if (err < 0) {
    r.error = "create '" + out_path + "': " + av_text(err);
    return r;
  }

  // Decoder for the sampled keyframes (stats).
  const std::vector<int64_t> sampled = stats_keyframes(scan);
  ImageStatsSampler stats(sampled);
  CodecPtr dec;
  if (const AVCodec* codec = avcodec_find_decoder(in_stream->codecpar->codec_id);
      codec != nullptr) {
    dec.reset(avcodec_alloc_context3(codec));
    if (dec && (avcodec_parameters_to_context(dec.get(), in_stream->codecpar) < 0 ||
                avcodec_open2(dec.get(), codec, nullptr) < 0)) {
      dec.reset();
    }
  }
  if (!dec) {
    r.error = "no decoder for the image stats of '" + source + "'";
    return r;
  }
  FramePtr frame = make_frame();
  double decode_s = 0.0;
  const auto decode_sampled = [&](const AVPacket* pkt) {
    const auto t0 = Clock::now();
    if (avcodec_send_packet(dec.get(), pkt) >= 0) {
      while (avcodec_receive_frame(dec.get(), frame.get()) == 0) {
        stats.add(*frame, 1);
        av_frame_unref(frame.get());
      }
    }
    decode_s += seconds_since(t0);
  };

  PacketPtr pkt = make_packet();
  int64_t k = 0;
  std::size_t next_sample = 0;
  while ((err = av_read_frame(in.fmt.get(), pkt.get())) >= 0) {
    if (pkt->stream_index != in.stream) {
      av_packet_unref(pkt.get());
      continue;
    }
    if (k >= scan.packets()) {
      r.error = "'" + source + "' changed while remuxing (more than " +
                std::to_string(scan.packets()) + " packets)";
      return r;
    }
    if (next_sample < sampled.size() && sampled[next_sample] == k) {
      ++next_sample;
      decode_sampled(pkt.get());
    }
    pkt->stream_index = st->index;
    pkt->pts = scan.display_index[static_cast<std::size_t>(k)];
    pkt->dts = k - scan.reorder_delay;
    pkt->duration = 1;
    pkt->pos = -1;
    av_packet_rescale_ts(pkt.get(), AVRational{1, fps}, st->time_base);
    err = av_write_frame(out, pkt.get());
    av_packet_unref(pkt.get());
    if (err < 0) {
      r.error = "write packet " + std::to_string(k) + " to '" + out_path + "': " + av_text(err);
      return r;
    }
    ++k;
  }
  if (err != AVERROR_EOF) {
    r.error = "read '" + source + "' after packet " + std::to_string(k) + ": " + av_text(err);
    return r;
  }
  if (k != scan.packets()) {
    r.error = "'" + source + "' changed while remuxing (" + std::to_string(k) +
              " packets, scanned " + std::to_string(scan.packets()) + ")";
    return r;
  }
  decode_sampled(nullptr);
  err = av_write_trailer(out);
  if (err >= 0) err = avio_closep(&out->pb);
  if (err < 0) {
    r.error = "finish '" + out_path + "': " + av_text(err);
    return r;
  }
  r.ok = true;
  r.frames_written = k;
  r.width_px = scan.width_px;
  r.height_px = scan.height_px;
  r.codec_name = scan.codec_name;
  r.pix_fmt =
      av_get_pix_fmt_name(static_cast<AVPixelFormat>(in_stream->codecpar->format)) != nullptr
          ? av_get_pix_fmt_name(static_cast<AVPixelFormat>(in_stream->codecpar->format))
          : "";
  r.stats = stats.result();
  r.decode_s = decode_s;
  r.encode_s = seconds_since(t_start) - decode_s;
  return r;
}

}  // namespace egomi::lerobot_video
