// Resize-with-pad of camera frames to the policy's input (openpi's image_tools semantics):
// scale by the smaller ratio so the whole frame fits, centre it, pad with black; convert
// to RGB uint8 and lay out as HWC or CHW.
//
// Threading: one instance per thread (it keeps scratch buffers). Throws std::invalid_argument
// on a frame whose size, step or encoding is inconsistent (the caller counts it).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace egomi::gateway {

enum class ImageLayout { kHwc, kChw };

class ImagePreprocessor {
 public:
  ImagePreprocessor(int width_px, int height_px, ImageLayout layout);
  // `encoding` is a kPixel* constant (Image.idl): 0 RGB8, 1 BGR8, 2 MONO8. Writes
  // height * width * 3 bytes into `out`.
  void process(const uint8_t* data, int width_px, int height_px, std::size_t step_bytes,
               uint8_t encoding, std::size_t available_bytes, std::vector<uint8_t>& out);
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  ImageLayout layout() const { return layout_; }
  // The numpy shape of an output image: (H, W, 3) or (3, H, W).
  std::vector<int64_t> shape() const;

 private:
  int width_px_;
  int height_px_;
  ImageLayout layout_;
  cv::Mat rgb_;
  cv::Mat resized_;
  cv::Mat padded_;
};

}  // namespace egomi::gateway
