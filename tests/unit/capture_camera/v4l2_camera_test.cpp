// V4l2Camera: open errors are results that name the device (a missing node, a file that is
// not a character device), never a crash; a live capture test runs only where a V4L2 device
// exists (this CI machine has none: it is skipped with the reason).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "capture_svc/camera/camera_grabber.hpp"
#include "capture_svc/camera/v4l2_camera.hpp"

namespace egomi::camera {
namespace {

std::string first_video_device() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("video", 0) == 0) return entry.path().string();
  }
  return "";
}

TEST(V4l2Camera, MissingDeviceIsAClearOpenError) {
  V4l2Options o;
  o.name = "wrist_left";
  o.device = "/dev/video-egomi-missing";
  V4l2Camera cam(o);
  const OpenResult r = cam.open();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("wrist_left"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("/dev/video-egomi-missing"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("No such file or directory"), std::string::npos) << r.error;
  EXPECT_FALSE(cam.is_open());
  CameraFrame f;
  EXPECT_EQ(CameraGrabber::capture(cam, 0, f), GrabStatus::kLost);
}

TEST(V4l2Camera, ARegularFileIsNotACamera) {
  const std::string path = "/tmp/egomi-not-a-camera-" + std::to_string(getpid());
  std::ofstream(path) << "x";
  V4l2Options o;
  o.device = path;
  V4l2Camera cam(o);
  const OpenResult r = cam.open();
  std::filesystem::remove(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("not a character device"), std::string::npos) << r.error;
}

TEST(V4l2Camera, CapturesFromARealDevice) {
  const std::string device = first_video_device();
  if (device.empty()) GTEST_SKIP() << "no /dev/video* on this machine: no V4L2 camera to capture from";
  V4l2Options o;
  o.device = device;
  o.width_px = 640;
  o.height_px = 480;
  V4l2Camera cam(o);
  const OpenResult r = cam.open();
  if (!r.ok()) GTEST_SKIP() << device << " exists but does not capture 640x480: " << r.error;
  CameraFrame f;
  GrabStatus s = GrabStatus::kRetry;
  for (int i = 0; i < 30 && s != GrabStatus::kFrame; ++i) s = CameraGrabber::capture(cam, 0, f);
  ASSERT_EQ(s, GrabStatus::kFrame);
  EXPECT_EQ(f.image.size(), cv::Size(640, 480));
  EXPECT_EQ(f.image.type(), CV_8UC3);
  EXPECT_GT(f.stamp_realtime_ns, 0);
}

}  // namespace
}  // namespace egomi::camera
