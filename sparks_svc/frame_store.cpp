// Downscaled frame slots (frame_store.hpp).
#include "sparks_svc/frame_store.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace egomi::sparks {

int bytes_per_pixel(uint8_t encoding) {
  switch (encoding) {
    case 0: return 3;  // kPixelRgb8
    case 1: return 3;  // kPixelBgr8
    case 2: return 1;  // kPixelMono8
    default: return 0;
  }
}

void fit_size(int width_px, int height_px, int max_width_px, int max_height_px, int* out_width_px,
              int* out_height_px) {
  const double scale = std::min({1.0, static_cast<double>(max_width_px) / width_px,
                                 static_cast<double>(max_height_px) / height_px});
  *out_width_px = std::clamp(static_cast<int>(width_px * scale + 1e-9), 1, max_width_px);
  *out_height_px = std::clamp(static_cast<int>(height_px * scale + 1e-9), 1, max_height_px);
}

FrameStore::FrameStore(std::size_t slots, int max_width_px, int max_height_px)
    : slots_(slots), max_width_px_(max_width_px), max_height_px_(max_height_px) {
  if (max_width_px < 1 || max_height_px < 1 ||
      static_cast<std::size_t>(max_width_px) * static_cast<std::size_t>(max_height_px) * 3 > kFrameMaxBytes) {
    std::fprintf(stderr, "FrameStore: keyframe box %dx%d exceeds %zu bytes\n", max_width_px, max_height_px,
                 kFrameMaxBytes);
    std::abort();
  }
  for (StoredFrame& f : slots_) f.pixels.assign(kFrameMaxBytes, 0);
}

bool FrameStore::store(std::size_t slot, const uint8_t* data, std::size_t data_bytes, int width_px,
                       int height_px, std::size_t step_bytes, uint8_t encoding, std::string* error) {
  const int bpp = bytes_per_pixel(encoding);
  const auto fail = [error](std::string message) {
    if (error != nullptr) *error = std::move(message);
    return false;
  };
  if (bpp == 0) return fail("unknown pixel encoding " + std::to_string(encoding));
  if (width_px < 1 || height_px < 1) {
    return fail("empty image " + std::to_string(width_px) + "x" + std::to_string(height_px));
  }
  if (step_bytes < static_cast<std::size_t>(width_px) * static_cast<std::size_t>(bpp)) {
    return fail("row stride " + std::to_string(step_bytes) + " below width * bytes per pixel");
  }
  if (static_cast<std::size_t>(height_px) * step_bytes > data_bytes) {
    return fail("image of " + std::to_string(height_px) + " rows of " + std::to_string(step_bytes) +
                " bytes exceeds its " + std::to_string(data_bytes) + " byte buffer");
  }
  int w = 0, h = 0;
  fit_size(width_px, height_px, max_width_px_, max_height_px_, &w, &h);
  StoredFrame& f = slots_[slot];
  const std::size_t out_step = static_cast<std::size_t>(w) * static_cast<std::size_t>(bpp);
  // Box filter: output pixel (x, y) averages source columns [x*W/w, (x+1)*W/w) and rows alike.
  // Source rows are summed sequentially into one row of column sums (stack arrays bounded by
  // the 320-pixel keyframe width: nothing is allocated).
  std::array<int, 321> col_end{};      // col_end[x]: first source column of output column x+1
  std::array<uint32_t, 320 * 3> sums{};
  for (int x = 0; x < w; ++x) {
    col_end[static_cast<std::size_t>(x)] = std::max(static_cast<int>(static_cast<int64_t>(x) * width_px / w) + 1,
                                                    static_cast<int>(static_cast<int64_t>(x + 1) * width_px / w));
  }
  for (int y = 0; y < h; ++y) {
    const int y0 = static_cast<int>(static_cast<int64_t>(y) * height_px / h);
    const int y1 = std::max(y0 + 1, static_cast<int>(static_cast<int64_t>(y + 1) * height_px / h));
    std::fill(sums.begin(), sums.begin() + static_cast<std::ptrdiff_t>(out_step), 0u);
    for (int sy = y0; sy < y1; ++sy) {
      const uint8_t* px = data + static_cast<std::size_t>(sy) * step_bytes;
      int sx = 0;
      for (int x = 0; x < w; ++x) {
        uint32_t* sum = sums.data() + static_cast<std::size_t>(x * bpp);
        for (const int end = col_end[static_cast<std::size_t>(x)]; sx < end; ++sx, px += bpp) {
          for (int c = 0; c < bpp; ++c) sum[c] += px[c];
        }
      }
    }
    uint8_t* out = f.pixels.data() + static_cast<std::size_t>(y) * out_step;
    int x_begin = 0;
    for (int x = 0; x < w; ++x) {
      const int x_end = col_end[static_cast<std::size_t>(x)];
      const auto n = static_cast<uint32_t>((y1 - y0) * (x_end - x_begin));
      for (int c = 0; c < bpp; ++c) {
        out[x * bpp + c] = static_cast<uint8_t>((sums[static_cast<std::size_t>(x * bpp + c)] + n / 2) / n);
      }
      x_begin = x_end;
    }
  }
  f.width_px = static_cast<uint16_t>(w);
  f.height_px = static_cast<uint16_t>(h);
  f.step_bytes = static_cast<uint32_t>(out_step);
  f.encoding = encoding;
  return true;
}

void FrameStore::copy(std::size_t from, std::size_t to) {
  if (from == to) return;
  const StoredFrame& a = slots_[from];
  StoredFrame& b = slots_[to];
  b.step = a.step;
  b.stamp_ns = a.stamp_ns;
  b.source_seq = a.source_seq;
  b.view = a.view;
  b.width_px = a.width_px;
  b.height_px = a.height_px;
  b.step_bytes = a.step_bytes;
  b.encoding = a.encoding;
  std::memcpy(b.pixels.data(), a.pixels.data(), a.used_bytes());
}

}  // namespace egomi::sparks
