// The samples EpisodeRecorder takes, free of DDS so that an in-process producer (the
// scripted operator, tests, benchmarks) records through the same code as the service.
// Frames and units as in the IDL (idl/Vr.idl, Gripper.idl, EndEffector.idl, Image.idl):
// robot convention (z up, x forward), metres, quaternions (x, y, z, w), stamps int64 ns of
// CLOCK_REALTIME taken at capture or measurement.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace egomi::recorder {

// Pixel layouts accepted by add_frame (the kPixel* constants of Image.idl).
enum class PixelFormat : uint8_t { kRgb8 = 0, kBgr8 = 1, kMono8 = 2 };

// One camera frame, borrowed for the duration of add_frame (which copies it).
struct FrameView {
  const uint8_t* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  std::size_t step_bytes = 0;   // bytes per row, >= width_px * bytes per pixel
  PixelFormat format = PixelFormat::kRgb8;
  int64_t stamp_ns = 0;         // capture time, CLOCK_REALTIME
};

// A pose X_AB: p_AB in metres and R_AB as a unit quaternion (x, y, z, w).
struct PoseSample {
  std::array<double, 3> position_m{0.0, 0.0, 0.0};
  std::array<double, 4> orientation_xyzw{0.0, 0.0, 0.0, 1.0};
};

struct VrControllerSample {
  PoseSample X_VG;                     // grip pose in the VR world V
  float trigger = 0.0F;                // 0 released .. 1 pressed
  float squeeze = 0.0F;                // 0 .. 1
  uint32_t buttons = 0;                // bit i = WebXR gamepad button i pressed
  std::array<float, 2> thumbstick{0.0F, 0.0F};
  bool tracked = false;
};

// One VR frame (VrFrame): head and both controllers.
struct VrSample {
  int64_t stamp_ns = 0;                // host CLOCK_REALTIME at arrival
  int64_t display_time_ns = 0;         // predicted display time on the host clock
  uint32_t seq = 0;
  PoseSample X_VH;                     // headset in V
  bool head_tracked = false;
  VrControllerSample left;
  VrControllerSample right;
};

// A measured gripper state (GripperState).
struct GripperSample {
  int64_t stamp_ns = 0;                // time the status registers were read
  uint32_t seq = 0;
  float closure = 0.0F;                // measured, 0 open .. 1 closed
  float current_A = 0.0F;
  uint8_t object = 0;                  // GripperObject as its integer value
  uint8_t fault_code = 0;              // gFLT, 0 = none
  bool activated = false;
};

enum class Side : uint8_t { kLeft, kRight };

// The 29-D proprioceptive state (EeState), layout in EndEffector.idl.
struct EeSample {
  int64_t stamp_ns = 0;
  uint32_t seq = 0;
  uint8_t rot6d_layout = 0;            // Rot6dLayout as its integer value (0 = COLUMNS)
  std::array<double, 29> ee{};
};

}  // namespace egomi::recorder
