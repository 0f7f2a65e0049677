// LeRobot v2.1's image sampling (compute_stats.py sample_indices) reproduced exactly, and
// the per-channel statistics of known frames.
#include "capture_svc/lerobot_video/image_stats.hpp"

#include <gtest/gtest.h>

namespace egomi::lerobot_video {
namespace {

TEST(ImageStats, ShortEpisodesSampleEveryRow) {
  const auto idx = lerobot_sample_indices(50);
  ASSERT_EQ(idx.size(), 50U);
  for (std::size_t i = 0; i < idx.size(); ++i) EXPECT_EQ(idx[i], static_cast<int64_t>(i));
}

TEST(ImageStats, LongEpisodesSampleNToThePowerThreeQuarters) {
  // numpy: np.round(np.linspace(0, 1799, 276)).astype(int): 276 = int(1800 ** 0.75).
  const auto idx = lerobot_sample_indices(1800);
  ASSERT_EQ(idx.size(), 276U);
  EXPECT_EQ(idx.front(), 0);
  EXPECT_EQ(idx[1], 7);   // 1799/275 = 6.542 -> 7
  EXPECT_EQ(idx[2], 13);  // 13.084 -> 13
  EXPECT_EQ(idx.back(), 1799);
  // 200 frames: max(100, int(200^0.75) = 53) = 100 samples.
  EXPECT_EQ(lerobot_sample_indices(200).size(), 100U);
  EXPECT_TRUE(lerobot_sample_indices(0).empty());
}

TEST(ImageStats, SamplesInCountsSampledRowsOfARange) {
  ImageStatsSampler s(std::vector<int64_t>{0, 3, 3, 7});
  EXPECT_EQ(s.samples_in(0, 1), 1);
  EXPECT_EQ(s.samples_in(1, 3), 2);
  EXPECT_EQ(s.samples_in(4, 3), 0);
  EXPECT_EQ(s.samples_in(0, 100), 4);
}

TEST(ImageStats, TwoColoursGiveTheirMeanStdMinMax) {
  // An RGB24 frame half (255, 0, 0), half (0, 0, 255), large enough to be downsampled.
  FramePtr f = make_frame();
  f->format = AV_PIX_FMT_RGB24;
  f->width = 320;
  f->height = 240;
  ASSERT_GE(av_frame_get_buffer(f.get(), 0), 0);
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      uint8_t* p = f->data[0] + y * f->linesize[0] + x * 3;
      const bool left = x < 160;
      p[0] = left ? 255 : 0;
      p[1] = 0;
      p[2] = left ? 0 : 255;
    }
  }
  ImageStatsSampler s(int64_t{3});
  ASSERT_TRUE(s.add(*f, 3));
  const ImageStats st = s.result();
  EXPECT_EQ(st.count, 3);
  EXPECT_NEAR(st.mean[0], 0.5, 1e-9);
  EXPECT_NEAR(st.mean[1], 0.0, 1e-9);
  EXPECT_NEAR(st.mean[2], 0.5, 1e-9);
  EXPECT_NEAR(st.std[0], 0.5, 1e-9);
  EXPECT_NEAR(st.std[1], 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(st.min[0], 0.0);
  EXPECT_DOUBLE_EQ(st.max[2], 1.0);
}

}  // namespace
}  // namespace egomi::lerobot_video
