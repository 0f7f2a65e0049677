// Resize-with-pad: see image_preprocessor.hpp.
#include "policy_gateway/image_preprocessor.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace egomi::gateway {

ImagePreprocessor::ImagePreprocessor(int width_px, int height_px, ImageLayout layout)
    : width_px_(width_px), height_px_(height_px), layout_(layout),
      padded_(height_px, width_px, CV_8UC3) {}

std::vector<int64_t> ImagePreprocessor::shape() const {
  if (layout_ == ImageLayout::kChw) return {3, height_px_, width_px_};
  return {height_px_, width_px_, 3};
}

void ImagePreprocessor::process(const uint8_t* data, int width_px, int height_px,
                                std::size_t step_bytes, uint8_t encoding,
                                std::size_t available_bytes, std::vector<uint8_t>& out) {
  const int channels = encoding == 2 ? 1 : 3;
  if (encoding > 2) throw std::invalid_argument("unknown pixel encoding " + std::to_string(encoding));
  if (width_px <= 0 || height_px <= 0 ||
      step_bytes < static_cast<std::size_t>(width_px) * static_cast<std::size_t>(channels) ||
      step_bytes * static_cast<std::size_t>(height_px) > available_bytes) {
    throw std::invalid_argument("inconsistent image " + std::to_string(width_px) + "x" +
                                std::to_string(height_px) + " step " + std::to_string(step_bytes));
  }
  const cv::Mat src(height_px, width_px, channels == 1 ? CV_8UC1 : CV_8UC3,
                    const_cast<uint8_t*>(data), step_bytes);
  if (encoding == 1) cv::cvtColor(src, rgb_, cv::COLOR_BGR2RGB);
  else if (encoding == 2) cv::cvtColor(src, rgb_, cv::COLOR_GRAY2RGB);
  else rgb_ = src;
  const double ratio = std::max(static_cast<double>(width_px) / width_px_,
                                static_cast<double>(height_px) / height_px_);
  const int rw = std::clamp(static_cast<int>(width_px / ratio), 1, width_px_);
  const int rh = std::clamp(static_cast<int>(height_px / ratio), 1, height_px_);
  cv::resize(rgb_, resized_, cv::Size(rw, rh), 0, 0, cv::INTER_LINEAR);
  padded_.setTo(cv::Scalar::all(0));
  const int x0 = (width_px_ - rw) / 2;
  const int y0 = (height_px_ - rh) / 2;
  resized_.copyTo(padded_(cv::Rect(x0, y0, rw, rh)));
  const std::size_t plane = static_cast<std::size_t>(width_px_) * static_cast<std::size_t>(height_px_);
  out.resize(plane * 3);
  if (layout_ == ImageLayout::kHwc) {
    for (int y = 0; y < height_px_; ++y) {
      std::copy_n(padded_.ptr<uint8_t>(y), static_cast<std::size_t>(width_px_) * 3,
                  out.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px_) * 3);
    }
    return;
  }
  for (int y = 0; y < height_px_; ++y) {
    const uint8_t* row = padded_.ptr<uint8_t>(y);
    const std::size_t base = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px_);
    for (int x = 0; x < width_px_; ++x) {
      for (std::size_t c = 0; c < 3; ++c) out[c * plane + base + static_cast<std::size_t>(x)] = row[3 * x + static_cast<int>(c)];
    }
  }
}

}  // namespace egomi::gateway
