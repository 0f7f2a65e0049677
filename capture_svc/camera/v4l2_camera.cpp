// V4l2Camera: see v4l2_camera.hpp.
#include "capture_svc/camera/v4l2_camera.hpp"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <opencv2/imgproc.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "capture_svc/camera/pixel_convert.hpp"

namespace egomi::camera {

namespace {

std::string fourcc_text(double value) {
  const auto code = static_cast<uint32_t>(value);
  std::string text;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((code >> (8 * i)) & 0xFFU);
    text += (c >= 32 && c < 127) ? c : '?';
  }
  return text;
}

}  // namespace

V4l2Camera::V4l2Camera(V4l2Options options) : options_(std::move(options)), fps_(options_.fps) {}

OpenResult V4l2Camera::open() {
  close();
  struct stat st {};
  if (::stat(options_.device.c_str(), &st) != 0) {
    return OpenResult::failure("camera '" + options_.name + "': cannot open V4L2 device " +
                               options_.device + ": " + std::strerror(errno) +
                               " (no camera attached?)");
  }
  if (!S_ISCHR(st.st_mode)) {
    return OpenResult::failure("camera '" + options_.name + "': " + options_.device +
                               " is not a character device");
  }
  if (!capture_.open(options_.device, cv::CAP_V4L2)) {
    return OpenResult::failure("camera '" + options_.name + "': OpenCV's V4L2 backend could not open " +
                               options_.device + " (busy, no permission, or not a capture device)");
  }
  if (options_.fourcc.size() == 4) {
    const auto& f = options_.fourcc;
    capture_.set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]));
  }
  capture_.set(cv::CAP_PROP_FRAME_WIDTH, options_.width_px);
  capture_.set(cv::CAP_PROP_FRAME_HEIGHT, options_.height_px);
  capture_.set(cv::CAP_PROP_FPS, options_.fps);
  const int got_w = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
  const int got_h = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (got_w != options_.width_px || got_h != options_.height_px) {
    capture_.release();
    return OpenResult::failure("camera '" + options_.name + "': " + options_.device + " delivers " +
                               std::to_string(got_w) + "x" + std::to_string(got_h) + ", not the requested " +
                               std::to_string(options_.width_px) + "x" + std::to_string(options_.height_px));
  }
  const double got_fps = capture_.get(cv::CAP_PROP_FPS);
  if (std::isfinite(got_fps) && got_fps > 0.0) {
    if (std::fabs(got_fps - options_.fps) > 0.5) {
      spdlog::warn("camera '{}': {} runs at {} fps, {} requested", options_.name, options_.device, got_fps,
                   options_.fps);
    }
    fps_ = got_fps;
  }
  spdlog::info("camera '{}': {} open, {}x{} at {} fps, fourcc {}", options_.name, options_.device, got_w,
               got_h, fps_, fourcc_text(capture_.get(cv::CAP_PROP_FOURCC)));
  consecutive_failures_ = 0;
  return OpenResult::success();
}

void V4l2Camera::close() {
  if (capture_.isOpened()) capture_.release();
  capture_mono_ns_.reset();
}

GrabStatus V4l2Camera::grab() {
  if (!capture_.isOpened()) return GrabStatus::kLost;
  if (capture_.grab()) {
    consecutive_failures_ = 0;
    const double pos_ms = capture_.get(cv::CAP_PROP_POS_MSEC);
    capture_mono_ns_.reset();
    if (std::isfinite(pos_ms) && pos_ms > 0.0) {
      capture_mono_ns_ = static_cast<int64_t>(std::llround(pos_ms * 1e6));
    }
    return GrabStatus::kFrame;
  }
  ++consecutive_failures_;
  struct stat st {};
  if (::stat(options_.device.c_str(), &st) != 0 || consecutive_failures_ >= options_.lost_after_failures) {
    return GrabStatus::kLost;
  }
  return GrabStatus::kRetry;
}

GrabStatus V4l2Camera::retrieve(cv::Mat& image) {
  if (!capture_.retrieve(raw_bgr_) || raw_bgr_.empty()) return GrabStatus::kRetry;
  if (raw_bgr_.cols != options_.width_px || raw_bgr_.rows != options_.height_px || raw_bgr_.type() != CV_8UC3) {
    return GrabStatus::kRetry;
  }
  convert_from_bgr(raw_bgr_, options_.format, image);
  return GrabStatus::kFrame;
}

}  // namespace egomi::camera
