// convert_from_bgr (pixel_convert.hpp).
#include "capture_svc/camera/pixel_convert.hpp"

#include <opencv2/imgproc.hpp>

namespace egomi::camera {

void convert_from_bgr(const cv::Mat& bgr, PixelFormat format, cv::Mat& image) {
  switch (format) {
    case PixelFormat::kRgb8: cv::cvtColor(bgr, image, cv::COLOR_BGR2RGB); break;
    case PixelFormat::kBgr8: bgr.copyTo(image); break;
    case PixelFormat::kMono8: cv::cvtColor(bgr, image, cv::COLOR_BGR2GRAY); break;
  }
}

}  // namespace egomi::camera
