// FileCamera: plays a video file (mp4, avi, anything OpenCV's FFmpeg backend, CAP_FFMPEG, reads) as a
// camera, paced at the file's frame rate (or a configured one) on CLOCK_MONOTONIC.
//
// At the end of the file it either starts again from the first frame (loop: the file is
// reopened, which works for every container) or returns kEnd. Frames whose size differs
// from the first frame's are rejected (kRetry): a topic stream keeps one geometry.
//
// open() fails with a clear message for a missing or unreadable file, or one whose frame
// rate is unknown while no fps is configured.
//
// Threading: see CameraSource.
#pragma once

#include <opencv2/videoio.hpp>

#include <memory>
#include <string>

#include "capture_svc/camera/camera_source.hpp"
#include "capture_svc/camera/frame_pacer.hpp"

namespace egomi::camera {

struct FileCameraOptions {
  std::string name = "file";
  std::string path;
  bool loop = true;
  double fps = 0.0;  // 0: the file's own frame rate
  PixelFormat format = PixelFormat::kRgb8;
};

class FileCamera final : public CameraSource {
 public:
  explicit FileCamera(FileCameraOptions options);

  const std::string& name() const override { return options_.name; }
  std::string kind() const override { return "file"; }
  OpenResult open() override;
  void close() override;
  bool is_open() const override { return capture_.isOpened(); }
  GrabStatus grab() override;
  GrabStatus retrieve(cv::Mat& image) override;
  int width_px() const override { return width_px_; }
  int height_px() const override { return height_px_; }
  PixelFormat format() const override { return options_.format; }
  double fps() const override { return fps_; }

  // Frames in the file as the container reports it (may be an estimate), 0 if unknown.
  int64_t frame_count() const { return frame_count_; }
  // How many times playback wrapped to the start.
  uint64_t loops() const { return loops_; }

 private:
  bool open_capture();

  FileCameraOptions options_;
  cv::VideoCapture capture_;
  std::unique_ptr<FramePacer> pacer_;
  cv::Mat raw_bgr_;
  int width_px_ = 0;
  int height_px_ = 0;
  double fps_ = 0.0;
  int64_t frame_count_ = 0;
  uint64_t loops_ = 0;
  bool ended_ = false;
};

}  // namespace egomi::camera
