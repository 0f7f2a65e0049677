// VideoEncoder: the MP4 it writes reads back through libavformat with every frame, the
// right size and increasing times; a write failure (ENOSPC through the seam) is reported
// with the file and errno, and never crashes.
#include <gtest/gtest.h>

#include "capture_svc/recorder/recorder_error.hpp"
#include "capture_svc/recorder/video_encoder.hpp"
#include "capture_svc/recorder/video_probe.hpp"
#include "tests/unit/capture_recorder/test_util.hpp"

namespace egomi::recorder {
namespace {

TEST(VideoEncoder, Mp4ReadsBackWithFrameCountAndSize) {
  test::TempDir dir;
  const std::string path = dir.path() + "/v.mp4";
  constexpr int kW = 160;
  constexpr int kH = 120;
  constexpr int kFrames = 45;
  {
    VideoEncoder enc(FileWriter::create(path, nullptr), kW, kH, 30.0, EncoderOptions{});
    for (int i = 0; i < kFrames; ++i) {
      const auto px = test::synthetic_rgb(kW, kH, i);
      ASSERT_TRUE(enc.encode(px.data(), kW * 3, PixelFormat::kRgb8, i * 3000)) << enc.error();
    }
    ASSERT_TRUE(enc.finish()) << enc.error();
    EXPECT_GT(enc.bytes(), 0U);
  }
  const VideoProbe p = probe_video(path);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.width_px, kW);
  EXPECT_EQ(p.height_px, kH);
  EXPECT_EQ(p.frames, kFrames);
  EXPECT_GT(p.last_pts, p.first_pts);
}

TEST(VideoEncoder, BgrAndMonoInputs) {
  test::TempDir dir;
  for (const PixelFormat f : {PixelFormat::kBgr8, PixelFormat::kMono8}) {
    const std::string path = dir.path() + "/f" + std::to_string(static_cast<int>(f)) + ".mp4";
    VideoEncoder enc(FileWriter::create(path, nullptr), 64, 48, 30.0, EncoderOptions{});
    const auto px = test::synthetic_rgb(64, 48, 1);
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(enc.encode(px.data(), 64 * 3, f, i * 3000));
    ASSERT_TRUE(enc.finish()) << enc.error();
    EXPECT_EQ(probe_video(path).frames, 5);
  }
}

TEST(VideoEncoder, OddSizeIsRefused) {
  test::TempDir dir;
  EXPECT_THROW(VideoEncoder(FileWriter::create(dir.path() + "/o.mp4", nullptr), 63, 48, 30.0, EncoderOptions{}),
               RecorderError);
}

TEST(VideoEncoder, EnospcMidStreamIsAnErrorNotACrash) {
  test::TempDir dir;
  auto io = std::make_shared<test::FailingIo>(20'000, ENOSPC);
  const std::string path = dir.path() + "/full.mp4";
  VideoEncoder enc(FileWriter::create(path, io), 160, 120, 30.0, EncoderOptions{});
  bool failed = false;
  for (int i = 0; i < 300 && !failed; ++i) {
    const auto px = test::synthetic_rgb(160, 120, i * 7);
    failed = !enc.encode(px.data(), 160 * 3, PixelFormat::kRgb8, i * 3000) || !enc.flush();
  }
  if (!failed) failed = !enc.finish();
  ASSERT_TRUE(failed);
  EXPECT_NE(enc.error().find("No space left on device"), std::string::npos) << enc.error();
  EXPECT_NE(enc.error().find("full.mp4"), std::string::npos) << enc.error();
  EXPECT_FALSE(enc.finish());
}

}  // namespace
}  // namespace egomi::recorder
