// FrameStore: a fixed set of downscaled head frames, allocated once (slots x the keyframe
// size bound of idl/Sparks.idl, 320 x 240 x 3 bytes), so the service stores and publishes
// frames without allocating per step.
//
// store() box-filters a camera image (RGB8, BGR8 or MONO8, any size and row stride) down to
// fit max_width x max_height with its aspect ratio kept (never up): 1280x720 -> 320x180.
// The encoding is kept. Bad input (zero size, short stride, more rows than bytes, an unknown
// encoding) is rejected with a message and the slot is left as it was.
//
// Threading: not synchronised; the service guards it with its mutex.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sparks_svc/head_view.hpp"

namespace egomi::sparks {

inline constexpr std::size_t kFrameMaxBytes = 230400;  // egomi::msg::kKeyframeMaxBytes

struct StoredFrame {
  int64_t step = -1;        // selector step this frame belongs to (-1: empty)
  int64_t stamp_ns = 0;     // capture stamp of the source frame
  uint32_t source_seq = 0;  // camera seq of the source frame
  HeadView view = HeadView::missing();
  uint16_t width_px = 0;
  uint16_t height_px = 0;
  uint32_t step_bytes = 0;
  uint8_t encoding = 0;
  std::vector<uint8_t> pixels;  // kFrameMaxBytes, allocated once

  std::size_t used_bytes() const { return static_cast<std::size_t>(height_px) * step_bytes; }
};

// Bytes per pixel of an Image.idl encoding, 0 for an unknown one.
int bytes_per_pixel(uint8_t encoding);

// The size a width x height frame is downscaled to within the box (at least 1 x 1).
void fit_size(int width_px, int height_px, int max_width_px, int max_height_px, int* out_width_px,
              int* out_height_px);

class FrameStore {
 public:
  // max_width_px * max_height_px * 3 must be <= kFrameMaxBytes (aborts otherwise).
  FrameStore(std::size_t slots, int max_width_px, int max_height_px);

  // Downscales into slot `slot`. False and *error on bad input.
  bool store(std::size_t slot, const uint8_t* data, std::size_t data_bytes, int width_px, int height_px,
             std::size_t step_bytes, uint8_t encoding, std::string* error);
  StoredFrame& operator[](std::size_t slot) { return slots_[slot]; }
  const StoredFrame& operator[](std::size_t slot) const { return slots_[slot]; }
  // Copies the metadata and the used pixels (no allocation).
  void copy(std::size_t from, std::size_t to);
  std::size_t size() const { return slots_.size(); }
  std::size_t bytes_allocated() const { return slots_.size() * kFrameMaxBytes; }

 private:
  std::vector<StoredFrame> slots_;
  int max_width_px_;
  int max_height_px_;
};

}  // namespace egomi::sparks
