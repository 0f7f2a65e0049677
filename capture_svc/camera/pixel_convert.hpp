// OpenCV's capture backends deliver BGR; every source that reads from one converts to the
// topic's configured encoding here.
#pragma once

#include <opencv2/core.hpp>

#include "capture_svc/camera/camera_frame.hpp"

namespace egomi::camera {

// bgr (CV_8UC3) converted into image as rgb8, bgr8 (a copy) or mono8.
void convert_from_bgr(const cv::Mat& bgr, PixelFormat format, cv::Mat& image);

}  // namespace egomi::camera
