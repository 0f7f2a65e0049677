// ImageStatsSampler: LeRobot v2.1's image sampling and per-channel statistics.
#include "capture_svc/lerobot_video/image_stats.hpp"

#include <algorithm>
#include <cmath>

namespace egomi::lerobot_video {
namespace {

constexpr int kDownsampleThresholdPx = 300;  // auto_downsample_height_width's max_size_threshold
constexpr int kDownsampleTargetPx = 150;     // its target_size

}  // namespace

std::vector<int64_t> lerobot_sample_indices(int64_t n) {
  std::vector<int64_t> out;
  if (n <= 0) return out;
  const int64_t min_samples = std::min<int64_t>(100, n);
  const auto power = static_cast<int64_t>(std::pow(static_cast<double>(n), 0.75));
  const int64_t samples = std::max(min_samples, std::min<int64_t>(power, 10000));
  out.reserve(static_cast<std::size_t>(samples));
  for (int64_t k = 0; k < samples; ++k) {
    // numpy: linspace(0, n-1, samples) then round half to even.
    const double x = samples == 1 ? 0.0
                                  : static_cast<double>(k) * static_cast<double>(n - 1) /
                                        static_cast<double>(samples - 1);
    out.push_back(static_cast<int64_t>(std::nearbyint(x)));
  }
  return out;
}

ImageStatsSampler::ImageStatsSampler(int64_t rows) : rows_(lerobot_sample_indices(rows)) {}

ImageStatsSampler::ImageStatsSampler(std::vector<int64_t> sampled_rows)
    : rows_(std::move(sampled_rows)) {}

int64_t ImageStatsSampler::samples_in(int64_t first_row, int64_t count) const {
  const auto lo = std::lower_bound(rows_.begin(), rows_.end(), first_row);
  const auto hi = std::lower_bound(lo, rows_.end(), first_row + count);
  return hi - lo;
}

bool ImageStatsSampler::add(const AVFrame& frame, int64_t weight) {
  if (weight <= 0) return true;
  const int w = frame.width;
  const int h = frame.height;
  int out_w = w;
  int out_h = h;
  if (std::max(w, h) >= kDownsampleThresholdPx) {
    const int factor = std::max(w, h) / kDownsampleTargetPx;
    out_w = (w + factor - 1) / factor;  // len(range(0, w, factor))
    out_h = (h + factor - 1) / factor;
  }
  sws_.reset(sws_getCachedContext(sws_.release(), w, h, static_cast<AVPixelFormat>(frame.format),
                                  out_w, out_h, AV_PIX_FMT_RGB24, SWS_POINT, nullptr, nullptr,
                                  nullptr));
  if (!sws_) return false;
  rgb_.resize(static_cast<std::size_t>(out_w) * static_cast<std::size_t>(out_h) * 3);
  uint8_t* dst[1] = {rgb_.data()};
  const int dst_stride[1] = {out_w * 3};
  sws_scale(sws_.get(), frame.data, frame.linesize, 0, h, dst, dst_stride);
  std::array<uint64_t, 3> sum{};
  std::array<uint64_t, 3> sum_sq{};
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    for (std::size_t c = 0; c < 3; ++c) {
      const int v = rgb_[i + c];
      sum[c] += static_cast<uint64_t>(v);
      sum_sq[c] += static_cast<uint64_t>(v * v);
      min_[c] = std::min(min_[c], v);
      max_[c] = std::max(max_[c], v);
    }
  }
  const auto wd = static_cast<double>(weight);
  for (std::size_t c = 0; c < 3; ++c) {
    sum_[c] += wd * static_cast<double>(sum[c]);
    sum_sq_[c] += wd * static_cast<double>(sum_sq[c]);
  }
  pixels_ += weight * static_cast<int64_t>(out_w) * out_h;
  images_ += weight;
  return true;
}

ImageStats ImageStatsSampler::result() const {
  ImageStats s;
  s.count = images_;
  if (pixels_ == 0) return s;
  const auto n = static_cast<double>(pixels_);
  for (std::size_t c = 0; c < 3; ++c) {
    const double mean = sum_[c] / n;  // in 0..255
    const double var = std::max(0.0, sum_sq_[c] / n - mean * mean);
    s.min[c] = min_[c] / 255.0;
    s.max[c] = max_[c] / 255.0;
    s.mean[c] = mean / 255.0;
    s.std[c] = std::sqrt(var) / 255.0;
  }
  return s;
}

}  // namespace egomi::lerobot_video
