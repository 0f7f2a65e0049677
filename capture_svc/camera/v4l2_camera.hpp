// V4l2Camera: a UVC/V4L2 camera through OpenCV's VideoCapture with the CAP_V4L2 backend.
//
// open() checks that the device node exists (a clear "no such device" instead of OpenCV's
// warning), opens it, sets FOURCC (if given), width, height and fps explicitly and reads them
// back: a device that does not deliver the requested width x height is an open error (the
// ZED split and the topic size class depend on it); a different fps is only logged.
// OpenCV's V4L2 backend converts to BGR; retrieve() converts to format (RGB for rgb8, the
// topic's default; grey for mono8).
//
// Lost device: grab() returns kLost when the device node disappeared or `lost_after_failures`
// reads failed in a row; other failed reads are kRetry. capture_mono_ns() is the V4L2 buffer
// time (CAP_PROP_POS_MSEC; the kernel stamps buffers on CLOCK_MONOTONIC).
//
// Threading: see CameraSource.
#pragma once

#include <opencv2/videoio.hpp>

#include <string>

#include "capture_svc/camera/camera_source.hpp"

namespace egomi::camera {

struct V4l2Options {
  std::string name = "camera";
  std::string device = "/dev/video0";  // device node path
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;
  std::string fourcc;                  // "MJPG", "YUYV", ... or empty: the driver's default
  PixelFormat format = PixelFormat::kRgb8;
  int lost_after_failures = 10;
};

class V4l2Camera final : public CameraSource {
 public:
  explicit V4l2Camera(V4l2Options options);

  const std::string& name() const override { return options_.name; }
  std::string kind() const override { return "v4l2"; }
  OpenResult open() override;
  void close() override;
  bool is_open() const override { return capture_.isOpened(); }
  GrabStatus grab() override;
  GrabStatus retrieve(cv::Mat& image) override;
  std::optional<int64_t> capture_mono_ns() const override { return capture_mono_ns_; }
  int width_px() const override { return options_.width_px; }
  int height_px() const override { return options_.height_px; }
  PixelFormat format() const override { return options_.format; }
  double fps() const override { return fps_; }

  const V4l2Options& options() const { return options_; }

 private:
  V4l2Options options_;
  cv::VideoCapture capture_;
  cv::Mat raw_bgr_;
  double fps_;
  int consecutive_failures_ = 0;
  std::optional<int64_t> capture_mono_ns_;
};

}  // namespace egomi::camera
