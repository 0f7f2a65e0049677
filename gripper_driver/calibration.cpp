// Closure, speed, force and current conversions (see calibration.hpp).
#include "gripper_driver/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace egomi::gripper {
namespace {

uint8_t unit_to_byte(float v) {
  return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0F, 1.0F) * 255.0F));
}

}  // namespace

Calibration::Calibration(uint8_t open_raw, uint8_t closed_raw)
    : open_raw_(open_raw), closed_raw_(closed_raw) {
  if (open_raw >= closed_raw) {
    std::fprintf(stderr, "Calibration: open_raw %d must be below closed_raw %d\n", open_raw, closed_raw);
    std::abort();
  }
}

uint8_t Calibration::position_raw(float closure) const {
  const float c = std::clamp(closure, 0.0F, 1.0F);
  const float span = static_cast<float>(closed_raw_ - open_raw_);
  return static_cast<uint8_t>(std::lround(static_cast<float>(open_raw_) + c * span));
}

float Calibration::closure(uint8_t position_raw) const {
  const float span = static_cast<float>(closed_raw_ - open_raw_);
  return std::clamp(static_cast<float>(position_raw - open_raw_) / span, 0.0F, 1.0F);
}

uint8_t Calibration::speed_raw(float speed) { return unit_to_byte(speed); }
uint8_t Calibration::force_raw(float force) { return unit_to_byte(force); }

}  // namespace egomi::gripper
