// check_dataset_video catches what LeRobot loaders reject: a video at another frame rate,
// the recorder's variable-frame-rate raw MP4, a truncated file, a wrong frame count or codec.
#include "capture_svc/lerobot_video/video_check.hpp"

#include <gtest/gtest.h>

#include "capture_svc/lerobot_video/dataset_video.hpp"
#include "tests/unit/capture_lerobot_video/video_fixtures.hpp"

namespace egomi::lerobot_video {
namespace {

constexpr int kW = 64;
constexpr int kH = 48;

std::vector<int64_t> identity(int n) {
  std::vector<int64_t> m(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) m[static_cast<std::size_t>(i)] = i;
  return m;
}

std::string encode_h264(const test::TempDir& dir, int frames, int fps) {
  const std::string src = dir.file("src.mp4");
  const std::string out = dir.file("out_" + std::to_string(fps) + ".mp4");
  test::write_pattern_source(src, kW, kH, frames);
  VideoOutputOptions o;
  o.codec = VideoCodec::kH264;
  o.allow_remux = false;
  const VideoResult r = write_dataset_video(src, identity(frames), fps, out, o);
  EXPECT_TRUE(r.ok) << r.error;
  return out;
}

TEST(VideoCheck, GoodVideoPasses) {
  test::TempDir dir;
  const std::string out = encode_h264(dir, 20, 30);
  const VideoCheck c = check_dataset_video(out, 20, 30, "h264");
  EXPECT_TRUE(c.ok) << c.error;
  EXPECT_EQ(c.frames, 20);
  EXPECT_EQ(c.bad_frame, -1);
  EXPECT_EQ(c.width_px, kW);
}

TEST(VideoCheck, WrongFpsIsCaughtAtFrameOne) {
  test::TempDir dir;
  const std::string out = encode_h264(dir, 20, 25);
  const VideoCheck c = check_dataset_video(out, 20, 30);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.bad_frame, 1);
  EXPECT_NE(c.error.find("frame 1 of '" + out + "'"), std::string::npos) << c.error;
  EXPECT_NE(c.error.find("expected 1/30"), std::string::npos) << c.error;
}

TEST(VideoCheck, RecorderVariableFrameRateMp4IsRejected) {
  test::TempDir dir;
  const std::string raw = dir.file("raw.mp4");
  // Capture jitter: frame 7 arrives 10 ms late, frame 12 was dropped by the camera.
  test::write_source(
      raw, kW, kH, 20, [](int i) { return test::pattern_rgb(kW, kH, i); },
      [](int i) { return int64_t{i} * 3000 + (i == 7 ? 900 : 0) + (i >= 12 ? 3000 : 0); });
  const VideoCheck c = check_dataset_video(raw, 20, 30);
  EXPECT_FALSE(c.ok);
  EXPECT_GE(c.bad_frame, 0);
  EXPECT_LE(c.bad_frame, 7);
  EXPECT_NE(c.error.find("raw.mp4"), std::string::npos) << c.error;
}

TEST(VideoCheck, TruncatedFileIsRejected) {
  test::TempDir dir;
  const std::string out = encode_h264(dir, 30, 30);
  std::filesystem::resize_file(out, std::filesystem::file_size(out) * 2 / 3);
  const VideoCheck c = check_dataset_video(out, 30, 30);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find(out), std::string::npos) << c.error;
}

TEST(VideoCheck, WrongFrameCountAndCodecAreRejected) {
  test::TempDir dir;
  const std::string out = encode_h264(dir, 12, 30);
  VideoCheck c = check_dataset_video(out, 13, 30);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("has 12 frames, expected 13"), std::string::npos) << c.error;
  c = check_dataset_video(out, 12, 30, "av1");
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("is h264, expected av1"), std::string::npos) << c.error;
}

TEST(VideoCheck, MissingFileIsAnError) {
  const VideoCheck c = check_dataset_video("/nonexistent/episode.mp4", 1, 30);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("/nonexistent/episode.mp4"), std::string::npos) << c.error;
}

}  // namespace
}  // namespace egomi::lerobot_video
