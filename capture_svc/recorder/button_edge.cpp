// ButtonEdge: debounced rising edges of one button bit.
#include "capture_svc/recorder/button_edge.hpp"

#include <cstdlib>

#include <spdlog/spdlog.h>

namespace egomi::recorder {

ButtonEdge::ButtonEdge(int index, double debounce_s)
    : mask_(0), debounce_ns_(static_cast<int64_t>(debounce_s * 1e9)) {
  if (index < 0 || index > 31) {
    spdlog::critical("ButtonEdge: button index {} outside 0..31", index);
    std::abort();
  }
  mask_ = 1U << static_cast<unsigned>(index);
}

bool ButtonEdge::update(uint32_t buttons, int64_t now_mono_ns) {
  const bool pressed = (buttons & mask_) != 0;
  const bool rising = pressed && !pressed_;
  pressed_ = pressed;
  if (!rising) return false;
  if (any_accepted_ && now_mono_ns - last_accepted_mono_ns_ < debounce_ns_) return false;
  any_accepted_ = true;
  last_accepted_mono_ns_ = now_mono_ns;
  return true;
}

}  // namespace egomi::recorder
