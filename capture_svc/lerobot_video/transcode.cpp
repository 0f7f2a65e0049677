// Transcode: decoder thread -> bounded queue -> encoder, rows mapped to decoded frames.
#include "capture_svc/lerobot_video/transcode.hpp"

#include <chrono>
#include <thread>

#include "capture_svc/lerobot_video/bounded_queue.hpp"
#include "capture_svc/lerobot_video/dataset_encoder.hpp"
#include "capture_svc/lerobot_video/image_stats.hpp"
#include "capture_svc/lerobot_video/source_decoder.hpp"

extern "C" {
#include <libavutil/pixdesc.h>
}

namespace egomi::lerobot_video {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One decoded frame and the rows [first_row, first_row + rows) that show it; or, with no
// frame, the end of the stream (error empty) or the decoder's failure.
struct Item {
  FramePtr frame;
  int64_t first_row = 0;
  int64_t rows = 0;
  std::string error;
};

struct DecoderOutcome {
  double busy_s = 0.0;
  ImageStats stats;
};

void decode_rows(const std::string& source, const std::vector<int64_t>& map,
                 BoundedQueue<Item>& queue, DecoderOutcome& outcome) {
  const auto total_rows = static_cast<int64_t>(map.size());
  ImageStatsSampler stats(total_rows);
  SourceDecoder dec;
  const auto finish = [&](std::string error) {
    outcome.stats = stats.result();
    Item end;
    end.error = std::move(error);
    queue.push(std::move(end));
  };
  auto t0 = Clock::now();
  if (!dec.open(source)) {
    outcome.busy_s += seconds_since(t0);
    finish(dec.error());
    return;
  }
  int64_t row = 0;
  for (int64_t j = 0; row < total_rows; ++j) {
    FramePtr frame = make_frame();
    t0 = Clock::now();
    const int got = dec.next(frame.get());
    if (got < 0) {
      outcome.busy_s += seconds_since(t0);
      finish(dec.error());
      return;
    }
    if (got == 0) {
      outcome.busy_s += seconds_since(t0);
      finish("row " + std::to_string(row) + " shows source frame " +
             std::to_string(map[static_cast<std::size_t>(row)]) + " but '" + source +
             "' has only " + std::to_string(j) + " decodable frames");
      return;
    }
    int64_t rows = 0;
    while (row + rows < total_rows && map[static_cast<std::size_t>(row + rows)] == j) ++rows;
    if (rows > 0) {
      const int64_t weight = stats.samples_in(row, rows);
      if (weight > 0 && !stats.add(*frame, weight)) {
        outcome.busy_s += seconds_since(t0);
        finish("image stats of frame " + std::to_string(j) + " of '" + source +
               "': unsupported pixel format");
        return;
      }
    }
    outcome.busy_s += seconds_since(t0);
    if (rows == 0) continue;
    Item item;
    item.frame = std::move(frame);
    item.first_row = row;
    item.rows = rows;
    row += rows;
    if (!queue.push(std::move(item))) return;  // the encoder gave up
  }
  finish("");
}

}  // namespace

VideoResult transcode_to(const std::string& source, const std::vector<int64_t>& source_frame_of_row,
                         int fps, const std::string& out_path, const VideoOutputOptions& options) {
  VideoResult r;
  BoundedQueue<Item> queue(static_cast<std::size_t>(kQueueFrames));
  DecoderOutcome outcome;
  std::thread decoder([&] { decode_rows(source, source_frame_of_row, queue, outcome); });
  DatasetEncoder enc;
  bool opened = false;
  double encode_s = 0.0;
  std::string error;
  Item item;
  while (error.empty() && queue.pop(item)) {
    if (!item.frame) {
      error = item.error;
      break;
    }
    const auto t0 = Clock::now();
    if (!opened) {
      opened = true;
      r.width_px = item.frame->width;
      r.height_px = item.frame->height;
      if (!enc.open(out_path, r.width_px, r.height_px, fps, options)) error = enc.error();
    }
    for (int64_t k = 0; k < item.rows && error.empty(); ++k) {
      if (!enc.encode(*item.frame, item.first_row + k)) error = enc.error();
    }
    encode_s += seconds_since(t0);
  }
  queue.close();
  decoder.join();
  if (error.empty() && !opened) error = "no frame decoded from '" + source + "'";
  if (error.empty()) {
    const auto t0 = Clock::now();
    if (!enc.finish()) error = enc.error();
    encode_s += seconds_since(t0);
  } else {
    enc.finish();
  }
  r.decode_s = outcome.busy_s;
  r.encode_s = encode_s;
  if (!error.empty()) {
    r.error = error;
    return r;
  }
  r.ok = true;
  r.frames_written = enc.frames();
  r.codec_name = enc.codec_name();
  r.pix_fmt = av_get_pix_fmt_name(AV_PIX_FMT_YUV420P);
  r.stats = outcome.stats;
  return r;
}

}  // namespace egomi::lerobot_video
