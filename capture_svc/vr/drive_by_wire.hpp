// Drive-by-wire: VR trigger values to gripper closures, ticked at a fixed rate by the
// service (>= 50 Hz). Each tick commands every side whose trigger has been seen, with the
// latest trigger held (math::closure_from_trigger through the dead band) and stamped with
// that trigger sample's stamp_ns; when no frame has arrived for longer than timeout_s (the
// page went silent, the session ended, the socket dropped) it commands nothing, so the
// gripper driver holds its last command. A frame whose controller is absent or has no
// gamepad leaves that side's held trigger unchanged (it still counts as a sign of life).
//
// Before the first frame nothing is commanded. Threading: not thread-safe; the service
// guards it with a mutex (frames arrive on the server's I/O thread, ticks on its own).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

namespace egomi::capture {

struct DriveByWireOptions {
  double dead_band = 0.05;   // trigger values at or below this open the gripper fully
  double timeout_s = 0.25;   // frames further apart than this: stop commanding
  float speed = 1.0F;        // GripperCommand.speed, 0 .. 1
  float force = 0.5F;        // GripperCommand.force, 0 .. 1
};

enum class Side { kLeft = 0, kRight = 1 };

/// One side's command of a tick.
struct SideCommand {
  int64_t stamp_ns = 0;      // stamp of the trigger sample it comes from (host CLOCK_REALTIME)
  float closure = 0.0F;      // 0 open .. 1 closed
  float trigger = 0.0F;      // the held trigger value it was mapped from
};

class DriveByWire {
 public:
  explicit DriveByWire(DriveByWireOptions options = {});

  /// A frame arrived at now_mono_ns (CLOCK_MONOTONIC) with the given triggers (nullopt:
  /// that side unknown this frame), stamped stamp_ns. Non-finite triggers are ignored.
  void on_frame(std::optional<double> trigger_left, std::optional<double> trigger_right,
                int64_t stamp_ns, int64_t now_mono_ns);

  /// The commands of a tick at now_mono_ns: per side, nullopt when there is nothing to send.
  std::array<std::optional<SideCommand>, 2> tick(int64_t now_mono_ns) const;

  /// True when frames are fresh enough to command (a frame within timeout_s).
  bool live(int64_t now_mono_ns) const;

  const DriveByWireOptions& options() const { return options_; }

 private:
  struct Held {
    bool valid = false;
    double trigger = 0.0;
    int64_t stamp_ns = 0;
  };
  DriveByWireOptions options_;
  std::array<Held, 2> held_{};
  int64_t last_frame_mono_ns_ = 0;
  bool any_frame_ = false;
};

}  // namespace egomi::capture
