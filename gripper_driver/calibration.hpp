// The only place where the 2F-85's vendor units meet the stack's: normalised closure
// (0 open .. 1 closed), speed and force (0 .. 1) and current in amperes against rPR, gPO,
// rSP, rFR (0..255) and gCU (about 10 mA per count).
//
// The fingers' travel in vendor units depends on the unit: a 2F-85 typically reports gPO 3
// fully open and about 228 fully closed. The calibration holds the two positions it reports
// (configured, or measured by the driver at activation) and maps closure linearly between
// them, clamped.
//
// Threading: a plain value. Construction aborts when open_raw >= closed_raw (callers
// validate configuration first).
#pragma once

#include <cstdint>

namespace egomi::gripper {

class Calibration {
 public:
  Calibration() = default;
  Calibration(uint8_t open_raw, uint8_t closed_raw);

  uint8_t open_raw() const { return open_raw_; }
  uint8_t closed_raw() const { return closed_raw_; }

  // Closure in [0, 1] (clamped; NaN is the caller's to reject) to rPR.
  uint8_t position_raw(float closure) const;
  // gPO to closure, clamped to [0, 1].
  float closure(uint8_t position_raw) const;

  // 0..1 to 0..255, rounded and clamped.
  static uint8_t speed_raw(float speed);
  static uint8_t force_raw(float force);
  // gCU to amperes.
  static float current_A(uint8_t current_raw) { return 0.01F * static_cast<float>(current_raw); }

 private:
  uint8_t open_raw_ = 3;
  uint8_t closed_raw_ = 228;
};

}  // namespace egomi::gripper
