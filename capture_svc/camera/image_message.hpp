// fill_image: copies a CameraFrame into an ImageHd or ImageVga sample (usually a loan in the
// writer's memory, see Writer<T>::loan): stamp_ns (the capture's CLOCK_REALTIME), seq,
// geometry, encoding (the kPixel* constant, equal to the PixelFormat value) and the pixel
// rows, packed (step_bytes = width_px * bytes per pixel). Bytes past height_px * step_bytes
// are left as they were (Image.idl: unspecified).
//
// Returns false, leaving the pixels untouched, when the frame does not fit the sample's
// size class or its OpenCV type does not match its format. Pure, any thread.
#pragma once

#include <cstdint>
#include <cstring>

#include "capture_svc/camera/camera_frame.hpp"

namespace egomi::camera {

template <class Image>
bool fill_image(Image& image, const CameraFrame& frame) {
  const cv::Mat& m = frame.image;
  const int bpp = bytes_per_pixel(frame.format);
  if (m.empty() || m.depth() != CV_8U || m.channels() != bpp) return false;
  if (m.cols > UINT16_MAX || m.rows > UINT16_MAX) return false;
  const std::size_t row_bytes = static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(bpp);
  const std::size_t bytes = row_bytes * static_cast<std::size_t>(m.rows);
  auto& data = image.data();
  if (bytes > data.size()) return false;
  image.stamp_ns(frame.stamp_realtime_ns);
  image.seq(frame.seq);
  image.width_px(static_cast<uint16_t>(m.cols));
  image.height_px(static_cast<uint16_t>(m.rows));
  image.step_bytes(static_cast<uint32_t>(row_bytes));
  image.encoding(static_cast<uint8_t>(frame.format));
  if (m.isContinuous()) {
    std::memcpy(data.data(), m.data, bytes);
  } else {
    for (int r = 0; r < m.rows; ++r) {
      std::memcpy(data.data() + static_cast<std::size_t>(r) * row_bytes, m.ptr(r), row_bytes);
    }
  }
  return true;
}

}  // namespace egomi::camera
