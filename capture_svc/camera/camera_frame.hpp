// One captured camera frame as it leaves a CameraSource through CameraGrabber: the pixels,
// their layout, and the capture stamps on both clocks of the stack (services/core/clock.hpp).
//
// stamp_realtime_ns (CLOCK_REALTIME) is what goes on the topic's stamp_ns; stamp_mono_ns
// (CLOCK_MONOTONIC) is for checks within the process (rates, latencies, monotonicity).
// Both are taken at capture, before decoding and colour conversion, not at publication.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string_view>

namespace egomi::camera {

// Pixel layouts a source can deliver; numbered like the kPixel* constants of Image.idl
// (kPixelRgb8 0, kPixelBgr8 1, kPixelMono8 2) so the topic's encoding is the enum value.
enum class PixelFormat : uint8_t { kRgb8 = 0, kBgr8 = 1, kMono8 = 2 };

inline int bytes_per_pixel(PixelFormat format) { return format == PixelFormat::kMono8 ? 1 : 3; }

inline std::string_view to_string(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRgb8: return "rgb8";
    case PixelFormat::kBgr8: return "bgr8";
    case PixelFormat::kMono8: return "mono8";
  }
  return "unknown";
}

struct CameraFrame {
  cv::Mat image;                          // CV_8UC3 in `format` order, or CV_8UC1 for mono8
  PixelFormat format = PixelFormat::kRgb8;
  int64_t stamp_realtime_ns = 0;          // capture time, CLOCK_REALTIME (the topic's stamp_ns)
  int64_t stamp_mono_ns = 0;              // the same instant on CLOCK_MONOTONIC
  uint32_t seq = 0;                       // +1 per captured frame of this camera, from 0
};

}  // namespace egomi::camera
