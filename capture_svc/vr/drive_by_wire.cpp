// Drive-by-wire trigger hold and timeout: see drive_by_wire.hpp.
#include "capture_svc/vr/drive_by_wire.hpp"

#include <cmath>

#include "services/math/trigger_mapping.hpp"

namespace egomi::capture {

DriveByWire::DriveByWire(DriveByWireOptions options) : options_(options) {}

void DriveByWire::on_frame(std::optional<double> trigger_left, std::optional<double> trigger_right,
                           int64_t stamp_ns, int64_t now_mono_ns) {
  any_frame_ = true;
  last_frame_mono_ns_ = now_mono_ns;
  const std::array<std::optional<double>, 2> triggers{trigger_left, trigger_right};
  for (std::size_t i = 0; i < 2; ++i) {
    if (!triggers[i] || !std::isfinite(*triggers[i])) continue;
    held_[i] = Held{true, *triggers[i], stamp_ns};
  }
}

bool DriveByWire::live(int64_t now_mono_ns) const {
  return any_frame_ && static_cast<double>(now_mono_ns - last_frame_mono_ns_) * 1e-9 <= options_.timeout_s;
}

std::array<std::optional<SideCommand>, 2> DriveByWire::tick(int64_t now_mono_ns) const {
  std::array<std::optional<SideCommand>, 2> out;
  if (!live(now_mono_ns)) return out;
  for (std::size_t i = 0; i < 2; ++i) {
    if (!held_[i].valid) continue;
    SideCommand c;
    c.stamp_ns = held_[i].stamp_ns;
    c.trigger = static_cast<float>(held_[i].trigger);
    c.closure = static_cast<float>(math::closure_from_trigger(held_[i].trigger, options_.dead_band));
    out[i] = c;
  }
  return out;
}

}  // namespace egomi::capture
