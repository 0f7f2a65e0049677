// The capture_vr service (egomi_vr_svc): serves the WebXR page (VrServer), publishes every
// page frame on vr/frame in the robot convention, and drives the grippers by wire from the
// triggers.
//
// Threads: the server's I/O thread converts and publishes each frame as it arrives
// (vr/frame, egomi.sensor; stamp_ns = host receive time, display_time_ns = the predicted
// display time on the host clock, seq +1 per published frame) and updates the
// drive-by-wire state; the run() thread ticks drive-by-wire at drive_by_wire.rate_hz
// (CLOCK_MONOTONIC deadlines) and publishes gripper/{left,right}/command (egomi.command)
// from the held triggers. Before the first frame, and while the page is silent for longer
// than drive_by_wire.timeout_s, no gripper command is published.
//
// Start-up failures (certificate, bind, missing page) return exit code 1 with the reason.
#pragma once

#include <filesystem>
#include <mutex>
#include <string>

#include "capture_svc/vr/drive_by_wire.hpp"
#include "capture_svc/vr/vr_server.hpp"
#include "services/dds/service_main.hpp"

namespace egomi::capture {

struct VrServiceConfig {
  VrServerOptions server;
  std::filesystem::path state_dir;   // certificate pair; empty: $XDG_STATE_HOME or ~/.local/state, /egomi/vr
  bool drive_by_wire = true;
  double drive_by_wire_rate_hz = 60.0;
  DriveByWireOptions dbw;
};

/// Reads the section (see README.md for every key). Throws config::ConfigError.
VrServiceConfig read_vr_config(const config::Section& section);

class VrService final : public dds::Service {
 public:
  void configure(const config::Section& section) override;
  int run(dds::Node& node, ShutdownSignal& shutdown) override;

 private:
  void drive_by_wire_loop(dds::Node& node, ShutdownSignal& shutdown);

  VrServiceConfig config_;
  std::mutex dbw_mutex_;
  DriveByWire dbw_;
};

}  // namespace egomi::capture
