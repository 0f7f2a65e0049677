// Test-only CameraSources for capture_svc/camera's unit tests: a synthetic side-by-side
// camera (left half, right half and a frame counter in known colours) and a scripted source
// whose open failures, lost device and exceptions happen on chosen calls.
#pragma once

#include <opencv2/imgproc.hpp>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "capture_svc/camera/camera_source.hpp"

namespace egomi::camera::test_sources {

// Side-by-side frames: the left half filled with kLeft, the right half with kRight, and the
// top-left pixel of each half holding the frame counter (mod 256) in its first channel.
class SyntheticSbsSource final : public CameraSource {
 public:
  static constexpr uint8_t kLeft[3] = {200, 10, 20};
  static constexpr uint8_t kRight[3] = {10, 20, 220};

  SyntheticSbsSource(int sbs_width_px, int height_px, std::string name = "zed")
      : name_(std::move(name)), width_px_(sbs_width_px), height_px_(height_px) {}

  const std::string& name() const override { return name_; }
  std::string kind() const override { return "synthetic"; }
  OpenResult open() override {
    open_ = true;
    return OpenResult::success();
  }
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  GrabStatus grab() override { return open_ ? GrabStatus::kFrame : GrabStatus::kLost; }
  GrabStatus retrieve(cv::Mat& image) override {
    image.create(height_px_, width_px_, CV_8UC3);
    const int half = width_px_ / 2;
    image(cv::Rect(0, 0, half, height_px_)).setTo(cv::Scalar(kLeft[0], kLeft[1], kLeft[2]));
    image(cv::Rect(half, 0, width_px_ - half, height_px_)).setTo(cv::Scalar(kRight[0], kRight[1], kRight[2]));
    const auto n = static_cast<uint8_t>(count_++ & 0xFF);
    image.at<cv::Vec3b>(0, 0)[0] = n;
    image.at<cv::Vec3b>(0, half)[0] = n;
    return GrabStatus::kFrame;
  }
  int width_px() const override { return width_px_; }
  int height_px() const override { return height_px_; }
  PixelFormat format() const override { return PixelFormat::kRgb8; }
  double fps() const override { return 30.0; }

 private:
  std::string name_;
  int width_px_;
  int height_px_;
  bool open_ = false;
  int count_ = 0;
};

// A 32x24 source whose behaviour is scripted per call; counts are atomics so the test thread
// can read them while the grab thread runs.
class ScriptedSource final : public CameraSource {
 public:
  int fail_opens = 0;         // the first N open() calls fail
  int lost_after_frames = -1; // grab() returns kLost after this many frames (once)
  int throw_on_grab = -1;     // grab() number N (0-based) throws std::runtime_error
  int retry_every = 0;        // every Nth grab returns kRetry (0: never)
  std::chrono::milliseconds period{5};
  std::atomic<int> opens{0};
  std::atomic<int> grabs{0};

  const std::string& name() const override { return name_; }
  std::string kind() const override { return "scripted"; }
  OpenResult open() override {
    const int n = opens++;
    if (n < fail_opens) return OpenResult::failure("scripted open failure " + std::to_string(n));
    open_ = true;
    return OpenResult::success();
  }
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  GrabStatus grab() override {
    const int n = grabs++;
    std::this_thread::sleep_for(period);
    if (n == throw_on_grab) throw std::runtime_error("scripted exception");
    if (lost_after_frames >= 0 && frames_ == lost_after_frames && !lost_once_) {
      lost_once_ = true;
      return GrabStatus::kLost;
    }
    if (retry_every > 0 && n % retry_every == retry_every - 1) return GrabStatus::kRetry;
    ++frames_;
    return GrabStatus::kFrame;
  }
  GrabStatus retrieve(cv::Mat& image) override {
    image.create(24, 32, CV_8UC3);
    image.setTo(cv::Scalar(frames_ & 0xFF, 0, 0));
    return GrabStatus::kFrame;
  }
  int width_px() const override { return 32; }
  int height_px() const override { return 24; }
  PixelFormat format() const override { return PixelFormat::kRgb8; }
  double fps() const override { return 200.0; }

 private:
  std::string name_ = "scripted";
  bool open_ = false;
  int frames_ = 0;
  bool lost_once_ = false;
};

}  // namespace egomi::camera::test_sources
