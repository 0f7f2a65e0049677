// write_dataset_video: the remux path copies the recorder's packets unchanged onto the
// 1/fps grid; the AV1 and H.264 encode paths show the mapped source frame at every row
// (repeats and skips) and pass check_dataset_video; bad input is a specific error that
// leaves neither the output nor a .tmp behind; image stats of a solid colour are that colour.
#include "capture_svc/lerobot_video/dataset_video.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "capture_svc/lerobot_video/video_check.hpp"
#include "tests/unit/capture_lerobot_video/video_fixtures.hpp"

namespace egomi::lerobot_video {

// Readable parameter values in test output (found by argument-dependent lookup).
void PrintTo(VideoCodec c, std::ostream* os);
void PrintTo(VideoCodec c, std::ostream* os) { *os << (c == VideoCodec::kAv1 ? "av1" : "h264"); }

namespace {

constexpr int kW = 160;
constexpr int kH = 120;
constexpr int kFps = 30;

std::vector<int64_t> identity(int n) {
  std::vector<int64_t> m(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) m[static_cast<std::size_t>(i)] = i;
  return m;
}

// 30 source frames -> 36 rows: frame 1 twice, 6 three times, 29 four times; 4, 8, 15 skipped.
std::vector<int64_t> repeats_and_skips() {
  std::vector<int64_t> m;
  for (int64_t j = 0; j < 30; ++j) {
    if (j == 4 || j == 8 || j == 15) continue;
    const int copies = j == 1 ? 2 : j == 6 ? 3 : j == 29 ? 4 : 1;
    for (int c = 0; c < copies; ++c) m.push_back(j);
  }
  return m;
}

std::vector<int> as_int(const std::vector<int64_t>& v) { return {v.begin(), v.end()}; }

TEST(DatasetVideo, RemuxOfIdentityKeepsPacketsAndPutsFramesOnTheGrid) {
  test::TempDir dir;
  const std::string src = dir.file("head.mp4");
  const std::string out = dir.file("episode_000000.mp4");
  constexpr int kFrames = 45;
  test::write_pattern_source(src, kW, kH, kFrames);
  VideoOutputOptions o;
  o.codec = VideoCodec::kH264;
  const VideoResult r = write_dataset_video(src, identity(kFrames), kFps, out, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.remuxed);
  EXPECT_EQ(r.frames_written, kFrames);
  EXPECT_EQ(r.codec_name, "h264");
  EXPECT_EQ(r.pix_fmt, "yuv420p");
  EXPECT_EQ(r.width_px, kW);
  EXPECT_EQ(r.height_px, kH);
  const VideoCheck c = check_dataset_video(out, kFrames, kFps, "h264");
  EXPECT_TRUE(c.ok) << c.error;
  EXPECT_EQ(test::packet_payloads(out), test::packet_payloads(src));
  // B-frames: packets in decode order, dts strictly increasing and never after pts.
  const auto times = test::packet_times(out);
  ASSERT_EQ(times.size(), static_cast<std::size_t>(kFrames));
  bool reordered = false;
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_LE(times[k].dts, times[k].pts) << "packet " << k;
    if (k > 0) {
      EXPECT_GT(times[k].dts, times[k - 1].dts) << "packet " << k;
      if (times[k].pts < times[k - 1].pts) reordered = true;
    }
  }
  EXPECT_TRUE(reordered) << "the source should have B-frames (x264 veryfast)";
  EXPECT_EQ(test::shown_indices(out), as_int(identity(kFrames)));
  EXPECT_FALSE(test::exists(out + ".tmp"));
}

TEST(DatasetVideo, IdentityEncodesWhenRemuxIsNotAllowed) {
  test::TempDir dir;
  const std::string src = dir.file("head.mp4");
  const std::string out = dir.file("out.mp4");
  test::write_pattern_source(src, kW, kH, 20);
  VideoOutputOptions o;
  o.codec = VideoCodec::kH264;
  o.allow_remux = false;
  const VideoResult r = write_dataset_video(src, identity(20), kFps, out, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.remuxed);
  EXPECT_TRUE(check_dataset_video(out, 20, kFps, "h264").ok);
  EXPECT_EQ(test::shown_indices(out), as_int(identity(20)));
}

TEST(DatasetVideo, IdentityOverAPrefixIsEncodedNotRemuxed) {
  test::TempDir dir;
  const std::string src = dir.file("head.mp4");
  const std::string out = dir.file("out.mp4");
  test::write_pattern_source(src, kW, kH, 20);
  VideoOutputOptions o;
  o.codec = VideoCodec::kH264;
  const VideoResult r = write_dataset_video(src, identity(12), kFps, out, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.remuxed);
  EXPECT_EQ(r.frames_written, 12);
  EXPECT_TRUE(check_dataset_video(out, 12, kFps).ok);
}

class EncodePath : public ::testing::TestWithParam<VideoCodec> {};

TEST_P(EncodePath, RepeatsAndSkipsShowTheMappedSourceFrame) {
  test::TempDir dir;
  const std::string src = dir.file("wrist_left.mp4");
  const std::string out = dir.file("episode_000001.mp4");
  test::write_pattern_source(src, kW, kH, 30);
  const auto map = repeats_and_skips();
  VideoOutputOptions o;
  o.codec = GetParam();
  const VideoResult r = write_dataset_video(src, map, kFps, out, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.remuxed);
  EXPECT_EQ(r.frames_written, static_cast<int64_t>(map.size()));
  const std::string codec = GetParam() == VideoCodec::kAv1 ? "av1" : "h264";
  EXPECT_EQ(r.codec_name, codec);
  EXPECT_EQ(r.pix_fmt, "yuv420p");
  const VideoCheck c = check_dataset_video(out, static_cast<int64_t>(map.size()), kFps, codec);
  EXPECT_TRUE(c.ok) << c.error;
  EXPECT_EQ(test::shown_indices(out), as_int(map));
  EXPECT_FALSE(test::exists(out + ".tmp"));
}

TEST_P(EncodePath, SolidColourStatsAreThatColour) {
  test::TempDir dir;
  const std::string src = dir.file("solid.mp4");
  const std::string out = dir.file("out.mp4");
  test::write_source(src, kW, kH, 40, [](int) { return test::solid_rgb(kW, kH, 200, 100, 50); });
  VideoOutputOptions o;
  o.codec = GetParam();
  auto map = identity(40);
  map.push_back(39);  // not the identity: the encode path
  const VideoResult r = write_dataset_video(src, map, kFps, out, o);
  ASSERT_TRUE(r.ok) << r.error;
  const std::array<double, 3> want{200 / 255.0, 100 / 255.0, 50 / 255.0};
  EXPECT_EQ(r.stats.count, 41);  // LeRobot samples every row of a short episode
  for (std::size_t ch = 0; ch < 3; ++ch) {
    EXPECT_NEAR(r.stats.mean[ch], want[ch], 0.02) << "channel " << ch;
    EXPECT_NEAR(r.stats.min[ch], want[ch], 0.03) << "channel " << ch;
    EXPECT_NEAR(r.stats.max[ch], want[ch], 0.03) << "channel " << ch;
    EXPECT_LT(r.stats.std[ch], 0.01) << "channel " << ch;
  }
}

INSTANTIATE_TEST_SUITE_P(Codecs, EncodePath,
                         ::testing::Values(VideoCodec::kAv1, VideoCodec::kH264));

TEST(DatasetVideo, RemuxStatsComeFromKeyframes) {
  test::TempDir dir;
  const std::string src = dir.file("solid.mp4");
  const std::string out = dir.file("out.mp4");
  test::write_source(src, kW, kH, 75, [](int) { return test::solid_rgb(kW, kH, 30, 160, 220); });
  const VideoResult r = write_dataset_video(src, identity(75), kFps, out, VideoOutputOptions{});
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(r.remuxed);
  EXPECT_EQ(r.stats.count, 3);  // keyframes at 0, 30, 60 (the recorder's one-second GOP)
  const std::array<double, 3> want{30 / 255.0, 160 / 255.0, 220 / 255.0};
  for (std::size_t ch = 0; ch < 3; ++ch)
    EXPECT_NEAR(r.stats.mean[ch], want[ch], 0.02) << "channel " << ch;
}

TEST(DatasetVideo, BadMappingsAreSpecificErrorsWithNothingLeftBehind) {
  test::TempDir dir;
  const std::string src = dir.file("head.mp4");
  const std::string out = dir.file("out.mp4");
  test::write_pattern_source(src, 64, 48, 10);
  VideoOutputOptions o;
  o.codec = VideoCodec::kH264;
  struct Case {
    std::vector<int64_t> map;
    int fps;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{}, kFps, "mapping is empty"},
      {{0, 1, -1}, kFps, "row 2 maps to negative source frame -1"},
      {{0, 2, 1}, kFps, "row 2 maps to source frame 1, before row 1's frame 2"},
      {{0, 1, 2}, 0, "fps 0 must be positive"},
      {{0, 5, 9, 10, 11},
       kFps,
       "row 3 shows source frame 10 but '" + src + "' has only 10 decodable frames"},
  };
  for (const Case& c : cases) {
    const VideoResult r = write_dataset_video(src, c.map, c.fps, out, o);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find(c.says), std::string::npos) << r.error;
    EXPECT_FALSE(test::exists(out));
    EXPECT_FALSE(test::exists(out + ".tmp"));
  }
}

TEST(DatasetVideo, MissingAndUndecodableSourcesAreErrors) {
  test::TempDir dir;
  const std::string out = dir.file("out.mp4");
  VideoResult r =
      write_dataset_video(dir.file("nope.mp4"), {0, 1}, kFps, out, VideoOutputOptions{});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("nope.mp4"), std::string::npos) << r.error;

  const std::string junk = dir.file("junk.mp4");
  {
    std::ofstream f(junk, std::ios::binary);
    for (int i = 0; i < 4096; ++i) f.put(static_cast<char>((i * 7919) & 0xff));
  }
  r = write_dataset_video(junk, {0, 1}, kFps, out, VideoOutputOptions{});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("junk.mp4"), std::string::npos) << r.error;
  EXPECT_FALSE(test::exists(out));
  EXPECT_FALSE(test::exists(out + ".tmp"));
}

TEST(DatasetVideo, TruncatedSourceIsAnErrorNamingTheFile) {
  test::TempDir dir;
  const std::string src = dir.file("cut.mp4");
  const std::string out = dir.file("out.mp4");
  test::write_pattern_source(src, kW, kH, 90);
  std::filesystem::resize_file(src, std::filesystem::file_size(src) / 2);
  VideoOutputOptions o;
  o.codec = VideoCodec::kH264;
  const VideoResult r = write_dataset_video(src, identity(90), kFps, out, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cut.mp4"), std::string::npos) << r.error;
  EXPECT_FALSE(test::exists(out));
  EXPECT_FALSE(test::exists(out + ".tmp"));
}

TEST(DatasetVideo, StaleTmpOfAKilledRunIsReplaced) {
  test::TempDir dir;
  const std::string src = dir.file("head.mp4");
  const std::string out = dir.file("out.mp4");
  test::write_pattern_source(src, 64, 48, 8);
  {
    std::ofstream f(out + ".tmp");
    f << "half a video";
  }
  const VideoResult r = write_dataset_video(src, identity(8), kFps, out, VideoOutputOptions{});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(test::exists(out + ".tmp"));
  EXPECT_TRUE(check_dataset_video(out, 8, kFps).ok);
}

}  // namespace
}  // namespace egomi::lerobot_video
