// ZedSplit: the mode table of PROTOCOLS.md §8, the crop of a synthetic side-by-side frame
// (left eye = left half, right eye, both), and the size check against the injected source.
#include <gtest/gtest.h>

#include <memory>

#include "capture_svc/camera/camera_grabber.hpp"
#include "capture_svc/camera/zed_split.hpp"
#include "tests/unit/capture_camera/test_sources.hpp"

namespace egomi::camera {
namespace {

using test_sources::SyntheticSbsSource;

TEST(ZedSplit, ModesMatchTheZed2iTable) {
  const ZedMode* vga = ZedSplit::find_mode("vga");
  const ZedMode* hd = ZedSplit::find_mode("720p");
  const ZedMode* fhd = ZedSplit::find_mode("1080p");
  const ZedMode* k2 = ZedSplit::find_mode("2k");
  ASSERT_TRUE(vga && hd && fhd && k2);
  EXPECT_EQ(vga->sbs_width_px, 1344);
  EXPECT_EQ(vga->height_px, 376);
  EXPECT_EQ(vga->max_fps, 100.0);
  EXPECT_EQ(hd->sbs_width_px, 2560);
  EXPECT_EQ(hd->height_px, 720);
  EXPECT_EQ(hd->max_fps, 60.0);
  EXPECT_EQ(fhd->sbs_width_px, 3840);
  EXPECT_EQ(fhd->height_px, 1080);
  EXPECT_EQ(fhd->max_fps, 30.0);
  EXPECT_EQ(k2->sbs_width_px, 4416);
  EXPECT_EQ(k2->height_px, 1242);
  EXPECT_EQ(k2->max_fps, 15.0);
  EXPECT_EQ(ZedSplit::find_mode("4k"), nullptr);
  EXPECT_EQ(ZedSplit::mode_names(), "vga, 720p, 1080p, 2k");
}

TEST(ZedSplit, SplitCropsTheHalvesOfASideBySideFrame) {
  cv::Mat sbs(4, 8, CV_8UC3);
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 8; ++u) sbs.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uint8_t>(u), static_cast<uint8_t>(v), 0);
  }
  const cv::Mat left = ZedSplit::split(sbs, ZedEye::kLeft);
  const cv::Mat right = ZedSplit::split(sbs, ZedEye::kRight);
  const cv::Mat both = ZedSplit::split(sbs, ZedEye::kBoth);
  ASSERT_EQ(left.size(), cv::Size(4, 4));
  ASSERT_EQ(right.size(), cv::Size(4, 4));
  ASSERT_EQ(both.size(), cv::Size(8, 4));
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 4; ++u) {
      EXPECT_EQ(left.at<cv::Vec3b>(v, u), cv::Vec3b(static_cast<uint8_t>(u), static_cast<uint8_t>(v), 0));
      EXPECT_EQ(right.at<cv::Vec3b>(v, u), cv::Vec3b(static_cast<uint8_t>(u + 4), static_cast<uint8_t>(v), 0));
    }
  }
}

TEST(ZedSplit, LeftEyeOfASyntheticVgaFrameIsTheLeftHalf) {
  const ZedMode& mode = *ZedSplit::find_mode("vga");
  ZedSplit zed(std::make_unique<SyntheticSbsSource>(mode.sbs_width_px, mode.height_px), mode, ZedEye::kLeft);
  ASSERT_TRUE(zed.open().ok());
  EXPECT_EQ(zed.width_px(), 672);
  EXPECT_EQ(zed.height_px(), 376);
  CameraFrame f;
  ASSERT_EQ(CameraGrabber::capture(zed, 0, f), GrabStatus::kFrame);
  ASSERT_EQ(f.image.size(), cv::Size(672, 376));
  const auto& c = SyntheticSbsSource::kLeft;
  // Every pixel but the counter pixel is the left half's colour: none of the right half leaked.
  cv::Mat mask;
  cv::inRange(f.image, cv::Scalar(c[0], c[1], c[2]), cv::Scalar(c[0], c[1], c[2]), mask);
  EXPECT_EQ(cv::countNonZero(mask), 672 * 376 - 1);
  EXPECT_EQ(f.image.at<cv::Vec3b>(0, 0)[0], 0);  // frame counter of the first frame
  EXPECT_EQ(f.image.at<cv::Vec3b>(375, 671), cv::Vec3b(c[0], c[1], c[2]));
  EXPECT_TRUE(f.image.isContinuous()) << "the crop is copied into a packed image";
}

TEST(ZedSplit, RightEyeAndBoth) {
  const ZedMode& mode = *ZedSplit::find_mode("vga");
  ZedSplit right(std::make_unique<SyntheticSbsSource>(mode.sbs_width_px, mode.height_px), mode, ZedEye::kRight);
  ASSERT_TRUE(right.open().ok());
  CameraFrame f;
  ASSERT_EQ(CameraGrabber::capture(right, 0, f), GrabStatus::kFrame);
  const auto& r = SyntheticSbsSource::kRight;
  EXPECT_EQ(f.image.at<cv::Vec3b>(10, 10), cv::Vec3b(r[0], r[1], r[2]));
  EXPECT_EQ(f.image.at<cv::Vec3b>(375, 0), cv::Vec3b(r[0], r[1], r[2]));

  ZedSplit both(std::make_unique<SyntheticSbsSource>(mode.sbs_width_px, mode.height_px), mode, ZedEye::kBoth);
  ASSERT_TRUE(both.open().ok());
  EXPECT_EQ(both.width_px(), 1344);
  ASSERT_EQ(CameraGrabber::capture(both, 0, f), GrabStatus::kFrame);
  EXPECT_EQ(f.image.size(), cv::Size(1344, 376));
}

TEST(ZedSplit, OpenFailsWhenTheSourceDoesNotDeliverTheModesFrame) {
  const ZedMode& mode = *ZedSplit::find_mode("720p");
  ZedSplit zed(std::make_unique<SyntheticSbsSource>(1344, 376), mode, ZedEye::kLeft);
  const OpenResult r = zed.open();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("2560x720"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("1344x376"), std::string::npos) << r.error;
  EXPECT_FALSE(zed.is_open());
}

TEST(ZedSplit, ParsesEyes) {
  EXPECT_EQ(ZedSplit::parse_eye("left"), ZedEye::kLeft);
  EXPECT_EQ(ZedSplit::parse_eye("right"), ZedEye::kRight);
  EXPECT_EQ(ZedSplit::parse_eye("both"), ZedEye::kBoth);
  EXPECT_EQ(ZedSplit::parse_eye("middle"), std::nullopt);
}

}  // namespace
}  // namespace egomi::camera
