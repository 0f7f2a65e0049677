// The drive-by-wire mapping from a VR trigger value to a gripper closure, shared by
// capture_svc (the real trigger stream) and gripper_driver's egomi_gripper_trigger (its
// stand-in): closure = clamp((trigger - dead_band) / (1 - dead_band), 0, 1).
// Header-only (constexpr) so that users need no extra library. Pure, thread-safe.
#pragma once

#include <algorithm>

namespace egomi::math {

/// The default dead band: a trigger resting slightly pressed still opens the gripper fully.
inline constexpr double kDefaultTriggerDeadBand = 0.05;

/// Gripper closure (0 open .. 1 closed) of a trigger value (0 released .. 1 fully pulled)
/// through a dead band in [0, 1): triggers at or below dead_band give 0, a full pull gives 1,
/// linear in between; values outside [0, 1] are clamped. A NaN trigger gives NaN (the caller
/// rejects it; the gripper driver rejects and counts a NaN closure).
constexpr double closure_from_trigger(double trigger, double dead_band = kDefaultTriggerDeadBand) {
  if (trigger != trigger) return trigger;  // NaN passes through, std::clamp would be unspecified
  return std::clamp((trigger - dead_band) / (1.0 - dead_band), 0.0, 1.0);
}

}  // namespace egomi::math
