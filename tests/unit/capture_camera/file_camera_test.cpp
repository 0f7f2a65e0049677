// FileCamera: plays a video the test writes first with cv::VideoWriter (MPEG-4 Part 2,
// "mp4v", in an .mp4 container; MJPG in .avi if this OpenCV cannot write mp4), frame by
// frame in order, at the file's frame rate, then ends or loops; clear errors for a missing
// or unreadable file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "capture_svc/camera/camera_grabber.hpp"
#include "capture_svc/camera/file_camera.hpp"

namespace egomi::camera {
namespace {

constexpr int kFrames = 12;
constexpr double kFps = 20.0;
constexpr int kWidth = 160;
constexpr int kHeight = 120;

// Frame i: grey level 20 * i on the left half, a red right half (BGR as OpenCV writes).
cv::Mat test_frame_bgr(int i) {
  cv::Mat f(kHeight, kWidth, CV_8UC3, cv::Scalar(0, 0, 200));
  f(cv::Rect(0, 0, kWidth / 2, kHeight)).setTo(cv::Scalar(20 * i, 20 * i, 20 * i));
  return f;
}

class FileCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string base = "/tmp/egomi-file-camera-" + std::to_string(getpid());
    cv::VideoWriter writer;
    path_ = base + ".mp4";
    if (!writer.open(path_, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), kFps, cv::Size(kWidth, kHeight))) {
      path_ = base + ".avi";
      ASSERT_TRUE(writer.open(path_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps, cv::Size(kWidth, kHeight)))
          << "this OpenCV writes neither mp4v/.mp4 nor MJPG/.avi";
      std::printf("note: mp4 writing unavailable, testing MJPG in %s\n", path_.c_str());
    }
    ::testing::Test::RecordProperty("video_file", path_);
    for (int i = 0; i < kFrames; ++i) writer.write(test_frame_bgr(i));
    writer.release();
  }
  void TearDown() override { std::remove(path_.c_str()); }

  FileCameraOptions options(bool loop) const {
    FileCameraOptions o;
    o.name = "file";
    o.path = path_;
    o.loop = loop;
    return o;
  }

  std::string path_;
};

TEST_F(FileCameraTest, PlaysEveryFrameInOrderAtTheFilesRateThenEnds) {
  FileCamera cam(options(false));
  const OpenResult r = cam.open();
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(cam.width_px(), kWidth);
  EXPECT_EQ(cam.height_px(), kHeight);
  EXPECT_NEAR(cam.fps(), kFps, 0.01);
  EXPECT_EQ(cam.frame_count(), kFrames);
  std::vector<CameraFrame> frames;
  for (uint32_t i = 0;; ++i) {
    CameraFrame f;
    const GrabStatus s = CameraGrabber::capture(cam, i, f);
    if (s == GrabStatus::kEnd) break;
    ASSERT_EQ(s, GrabStatus::kFrame);
    ASSERT_LE(frames.size(), static_cast<std::size_t>(kFrames)) << "does not end";
    frames.push_back(f);
  }
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(CameraGrabber::capture(cam, 99, frames.back()), GrabStatus::kEnd) << "stays ended";
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat& img = frames[static_cast<std::size_t>(i)].image;
    ASSERT_EQ(img.size(), cv::Size(kWidth, kHeight));
    // RGB on the way out: the right half is red in the first channel. Lossy codec: +-12.
    const cv::Vec3b right = img.at<cv::Vec3b>(kHeight / 2, 3 * kWidth / 4);
    EXPECT_GT(right[0], 170);
    EXPECT_LT(right[2], 40);
    const cv::Vec3b left = img.at<cv::Vec3b>(kHeight / 2, kWidth / 4);
    EXPECT_NEAR(left[1], 20 * i, 12) << "frame " << i << " out of order";
  }
  // Paced at 20 fps: 11 periods between the first and the last frame.
  const double span_s = static_cast<double>(frames.back().stamp_mono_ns - frames.front().stamp_mono_ns) * 1e-9;
  EXPECT_GE(span_s, (kFrames - 1) / kFps - 0.01);
  EXPECT_LT(span_s, (kFrames - 1) / kFps + 0.5);
  std::vector<double> dt_s;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    dt_s.push_back(static_cast<double>(frames[i].stamp_mono_ns - frames[i - 1].stamp_mono_ns) * 1e-9);
    EXPECT_GT(dt_s.back(), 0.0);
  }
  std::nth_element(dt_s.begin(), dt_s.begin() + dt_s.size() / 2, dt_s.end());
  EXPECT_NEAR(dt_s[dt_s.size() / 2], 1.0 / kFps, 0.2 / kFps) << "median frame period";
}

TEST_F(FileCameraTest, LoopsBackToTheFirstFrame) {
  FileCameraOptions o = options(true);
  o.fps = 200.0;  // configured rate overrides the file's
  FileCamera cam(o);
  ASSERT_TRUE(cam.open().ok());
  EXPECT_EQ(cam.fps(), 200.0);
  CameraFrame f;
  for (uint32_t i = 0; i < static_cast<uint32_t>(kFrames); ++i) {
    ASSERT_EQ(CameraGrabber::capture(cam, i, f), GrabStatus::kFrame);
  }
  EXPECT_EQ(cam.loops(), 0U);
  ASSERT_EQ(CameraGrabber::capture(cam, kFrames, f), GrabStatus::kFrame);
  EXPECT_EQ(cam.loops(), 1U);
  EXPECT_NEAR(f.image.at<cv::Vec3b>(kHeight / 2, kWidth / 4)[1], 0, 12) << "the first frame again";
}

TEST_F(FileCameraTest, MissingOrUnreadableFileIsAClearError) {
  FileCameraOptions o = options(false);
  o.path = "/tmp/egomi-no-such-video.mp4";
  FileCamera missing(o);
  OpenResult r = missing.open();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("/tmp/egomi-no-such-video.mp4"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("No such file"), std::string::npos) << r.error;
  CameraFrame none;
  EXPECT_EQ(CameraGrabber::capture(missing, 0, none), GrabStatus::kLost);

  const std::string junk = "/tmp/egomi-junk-video-" + std::to_string(getpid()) + ".mp4";
  std::ofstream(junk) << "not a video";
  o.path = junk;
  FileCamera unreadable(o);
  r = unreadable.open();
  std::remove(junk.c_str());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("cannot read"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace egomi::camera
