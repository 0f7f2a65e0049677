// FileCamera: see file_camera.hpp.
#include "capture_svc/camera/file_camera.hpp"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <opencv2/imgproc.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "capture_svc/camera/pixel_convert.hpp"

namespace egomi::camera {

FileCamera::FileCamera(FileCameraOptions options) : options_(std::move(options)) {}

bool FileCamera::open_capture() {
  capture_.release();
  return capture_.open(options_.path, cv::CAP_FFMPEG) && capture_.isOpened();
}

OpenResult FileCamera::open() {
  close();
  struct stat st {};
  if (::stat(options_.path.c_str(), &st) != 0) {
    return OpenResult::failure("camera '" + options_.name + "': cannot open video file '" + options_.path +
                               "': " + std::strerror(errno));
  }
  if (!open_capture()) {
    return OpenResult::failure("camera '" + options_.name + "': OpenCV cannot read video file '" +
                               options_.path + "' (unknown container or codec)");
  }
  const double file_fps = capture_.get(cv::CAP_PROP_FPS);
  fps_ = options_.fps > 0.0 ? options_.fps : file_fps;
  if (!std::isfinite(fps_) || fps_ <= 0.0 || fps_ > 1000.0) {
    capture_.release();
    return OpenResult::failure("camera '" + options_.name + "': video file '" + options_.path +
                               "' has no usable frame rate; set fps");
  }
  width_px_ = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
  height_px_ = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (width_px_ <= 0 || height_px_ <= 0) {
    capture_.release();
    return OpenResult::failure("camera '" + options_.name + "': video file '" + options_.path +
                               "' reports no frame size");
  }
  const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  frame_count_ = std::isfinite(count) && count > 0 ? static_cast<int64_t>(std::llround(count)) : 0;
  pacer_ = std::make_unique<FramePacer>(fps_);
  ended_ = false;
  spdlog::info("camera '{}': playing '{}', {}x{} at {} fps, {} frames, {}", options_.name, options_.path,
               width_px_, height_px_, fps_, frame_count_, options_.loop ? "looping" : "once");
  return OpenResult::success();
}

void FileCamera::close() {
  if (capture_.isOpened()) capture_.release();
}

GrabStatus FileCamera::grab() {
  if (ended_) return GrabStatus::kEnd;
  if (!capture_.isOpened()) return GrabStatus::kLost;
  pacer_->wait();
  if (capture_.grab()) return GrabStatus::kFrame;
  if (!options_.loop) {
    ended_ = true;
    return GrabStatus::kEnd;
  }
  if (!open_capture()) return GrabStatus::kLost;
  ++loops_;
  return capture_.grab() ? GrabStatus::kFrame : GrabStatus::kLost;
}

GrabStatus FileCamera::retrieve(cv::Mat& image) {
  if (!capture_.retrieve(raw_bgr_) || raw_bgr_.empty()) return GrabStatus::kRetry;
  if (raw_bgr_.cols != width_px_ || raw_bgr_.rows != height_px_) return GrabStatus::kRetry;
  if (raw_bgr_.type() == CV_8UC1) cv::cvtColor(raw_bgr_, raw_bgr_, cv::COLOR_GRAY2BGR);
  if (raw_bgr_.type() != CV_8UC3) return GrabStatus::kRetry;
  convert_from_bgr(raw_bgr_, options_.format, image);
  return GrabStatus::kFrame;
}

}  // namespace egomi::camera
