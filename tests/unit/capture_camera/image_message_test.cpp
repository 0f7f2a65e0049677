// fill_image: a frame's stamps, geometry, encoding and packed rows in an ImageVga/ImageHd
// sample; frames that do not fit the size class or whose type mismatches are refused.
#include <gtest/gtest.h>

#include <memory>

#include "capture_svc/camera/image_message.hpp"
#include "egomi_msgs/Image.h"

namespace egomi::camera {
namespace {

TEST(ImageMessage, FillsStampsGeometryEncodingAndRows) {
  CameraFrame f;
  f.image = cv::Mat(3, 4, CV_8UC3);
  for (int i = 0; i < 36; ++i) f.image.data[i] = static_cast<uint8_t>(i);
  f.format = PixelFormat::kRgb8;
  f.stamp_realtime_ns = 1'700'000'000'123'456'789;
  f.stamp_mono_ns = 42;
  f.seq = 17;
  auto img = std::make_unique<msg::ImageVga>();
  ASSERT_TRUE(fill_image(*img, f));
  EXPECT_EQ(img->stamp_ns(), 1'700'000'000'123'456'789);
  EXPECT_EQ(img->seq(), 17U);
  EXPECT_EQ(img->width_px(), 4);
  EXPECT_EQ(img->height_px(), 3);
  EXPECT_EQ(img->step_bytes(), 12U);
  EXPECT_EQ(img->encoding(), msg::kPixelRgb8);
  for (int i = 0; i < 36; ++i) EXPECT_EQ(img->data()[static_cast<std::size_t>(i)], i);
}

TEST(ImageMessage, PacksANonContinuousCrop) {
  cv::Mat sbs(2, 8, CV_8UC3);
  for (int i = 0; i < 48; ++i) sbs.data[i] = static_cast<uint8_t>(i);
  CameraFrame f;
  f.image = sbs(cv::Rect(4, 0, 4, 2));  // right half: rows 24 bytes apart in memory
  f.format = PixelFormat::kBgr8;
  auto img = std::make_unique<msg::ImageVga>();
  ASSERT_TRUE(fill_image(*img, f));
  EXPECT_EQ(img->encoding(), msg::kPixelBgr8);
  EXPECT_EQ(img->step_bytes(), 12U);
  EXPECT_EQ(img->data()[0], 12);
  EXPECT_EQ(img->data()[12], 36);
}

TEST(ImageMessage, EncodingsMatchTheIdlConstants) {
  EXPECT_EQ(static_cast<uint8_t>(PixelFormat::kRgb8), msg::kPixelRgb8);
  EXPECT_EQ(static_cast<uint8_t>(PixelFormat::kBgr8), msg::kPixelBgr8);
  EXPECT_EQ(static_cast<uint8_t>(PixelFormat::kMono8), msg::kPixelMono8);
}

TEST(ImageMessage, RefusesFramesThatDoNotFit) {
  CameraFrame f;
  f.image = cv::Mat(720, 1280, CV_8UC3, cv::Scalar(1, 2, 3));
  auto vga = std::make_unique<msg::ImageVga>();
  EXPECT_FALSE(fill_image(*vga, f)) << "1280x720 does not fit ImageVga";
  EXPECT_EQ(vga->width_px(), 0);
  auto hd = std::make_unique<msg::ImageHd>();
  EXPECT_TRUE(fill_image(*hd, f));
  f.format = PixelFormat::kMono8;  // 3 channels declared as mono
  EXPECT_FALSE(fill_image(*hd, f));
  f.image = cv::Mat();
  EXPECT_FALSE(fill_image(*hd, f));
}

}  // namespace
}  // namespace egomi::camera
