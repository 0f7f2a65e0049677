// CameraSource: what every camera behind camera/* looks like to CameraGrabber, whatever
// delivers the pixels (a V4L2 device, the ZED 2i's side-by-side frame, the simulated
// tabletop, an mp4 file).
//
// Capture is split in two, as OpenCV's VideoCapture does: grab() blocks until the next frame
// has been captured (or a short timeout), and retrieve() turns that frame into pixels of
// format(). CameraGrabber stamps the frame between the two, so decoding and colour conversion
// never count as capture time.
//
// Lifecycle: constructed closed; open() opens the device or file and fixes width_px(),
// height_px(), format() and fps(); close() releases it; open() again reopens (reconnect).
// Before open() succeeds the geometry accessors return the configured values.
//
// Threading: one thread at a time (the camera's grab thread). Nothing here throws for
// runtime conditions (a missing device, an unreadable file, a failed read): they are results.
// OpenCV may still throw cv::Exception from deep inside a backend; CameraGrabber catches it.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "capture_svc/camera/camera_frame.hpp"

namespace egomi::camera {

// The outcome of open(): empty error on success, else a sentence naming the device or file.
struct OpenResult {
  std::string error;
  bool ok() const { return error.empty(); }
  static OpenResult success() { return {}; }
  static OpenResult failure(std::string message) { return {std::move(message)}; }
};

enum class GrabStatus {
  kFrame,  // a frame was captured (grab) or converted (retrieve)
  kRetry,  // no frame this time (read timeout, a corrupt frame); the source stays open
  kLost,   // the device went away: close() and open() again with backoff
  kEnd,    // a finite source ended (a file without looping); nothing more will come
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;

  // The camera's name in logs and error counters ("head", "wrist_left").
  virtual const std::string& name() const = 0;
  // "v4l2", "zed", "sim", "file".
  virtual std::string kind() const = 0;

  virtual OpenResult open() = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;

  // Blocks until the next frame is captured: for devices until the driver hands over a
  // buffer, for paced sources until the frame's due time on CLOCK_MONOTONIC.
  virtual GrabStatus grab() = 0;
  // The grabbed frame as width_px() x height_px() pixels of format() in `image` (CV_8UC3 or
  // CV_8UC1). Call once after each grab() that returned kFrame.
  virtual GrabStatus retrieve(cv::Mat& image) = 0;

  // Where the source knows it: CLOCK_MONOTONIC time of the last grabbed frame's capture
  // (V4L2 buffer time). CameraGrabber uses it when it is plausible (in the last second).
  virtual std::optional<int64_t> capture_mono_ns() const { return std::nullopt; }

  virtual int width_px() const = 0;
  virtual int height_px() const = 0;
  virtual PixelFormat format() const = 0;
  virtual double fps() const = 0;
};

}  // namespace egomi::camera
