// Per-channel image statistics of one camera of one episode, as LeRobot v2.1 writes them
// into meta/episodes_stats.jsonl (shape (3,1,1), pixels scaled to [0,1]), computed the way
// lerobot/common/datasets/compute_stats.py does:
//   - rows sampled: n = max(min(100, N), min(floor(N^0.75), 10000)) indices
//     round(linspace(0, N-1, n)) (sample_indices / estimate_num_samples);
//   - each sampled image downsampled when its larger side is >= 300 px, by the integer
//     factor larger_side / 150, taking every factor-th pixel (auto_downsample_height_width;
//     here a nearest-neighbour scale to the same size);
//   - min, max, mean and population std over all pixels of all sampled images; count is
//     the number of sampled images.
//
// Threading: one ImageStatsSampler per video, used from one thread.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "capture_svc/lerobot_video/libav_util.hpp"

namespace egomi::lerobot_video {

struct ImageStats {
  std::array<double, 3> min{};  // R, G, B in [0, 1]
  std::array<double, 3> max{};
  std::array<double, 3> mean{};
  std::array<double, 3> std{};  // population standard deviation
  int64_t count = 0;            // images sampled
};

// LeRobot's sampled indices of a sequence of n items (sorted, may repeat for tiny n).
std::vector<int64_t> lerobot_sample_indices(int64_t n);

class ImageStatsSampler {
 public:
  // Samples among rows 0 .. rows-1 (LeRobot's indices).
  explicit ImageStatsSampler(int64_t rows);
  // Given explicit sample positions (sorted), e.g. the keyframes chosen by the remux path.
  explicit ImageStatsSampler(std::vector<int64_t> sampled_rows);

  // How many sampled rows fall in [first_row, first_row + count).
  int64_t samples_in(int64_t first_row, int64_t count) const;
  // Adds the frame (any pixel format libswscale reads) weight times. False when the
  // frame cannot be converted (unknown pixel format).
  bool add(const AVFrame& frame, int64_t weight);
  ImageStats result() const;

 private:
  std::vector<int64_t> rows_;
  std::array<double, 3> sum_{};
  std::array<double, 3> sum_sq_{};
  std::array<int, 3> min_{255, 255, 255};
  std::array<int, 3> max_{0, 0, 0};
  int64_t pixels_ = 0;
  int64_t images_ = 0;
  SwsPtr sws_;
  std::vector<uint8_t> rgb_;
};

}  // namespace egomi::lerobot_video
