// ButtonEdge: turns a controller's button bit mask (VrController.buttons, one VrFrame at a
// time) into start/stop toggles: a press (released -> pressed) of the configured button
// toggles, a press within debounce_s of the previous accepted one is ignored, and holding
// the button does nothing more. Before the first frame the button counts as released.
//
// Threading: one thread at a time (the vr/frame reader's callback).
#pragma once

#include <cstdint>

namespace egomi::recorder {

class ButtonEdge {
 public:
  // index: WebXR gamepad button index, 0..31.
  ButtonEdge(int index, double debounce_s);
  // True when this frame is an accepted press. now_mono_ns: CLOCK_MONOTONIC.
  bool update(uint32_t buttons, int64_t now_mono_ns);

 private:
  uint32_t mask_;
  int64_t debounce_ns_;
  bool pressed_ = false;
  int64_t last_accepted_mono_ns_ = 0;
  bool any_accepted_ = false;
};

}  // namespace egomi::recorder
