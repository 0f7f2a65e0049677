// The capture_vr service: see vr_service.hpp.
#include "capture_svc/vr/vr_service.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include "capture_svc/vr/self_signed_certificate.hpp"
#include "egomi_msgs/Gripper.h"
#include "egomi_msgs/Vr.h"
#include "services/core/clock.hpp"
#include "services/dds/topics.hpp"
#include "services/math/math_error.hpp"

namespace egomi::capture {
namespace {

std::filesystem::path default_web_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/egomi/vr";
  return exe.parent_path().parent_path() / "share/egomi/vr";
}

// $XDG_STATE_HOME/egomi/vr, else ~/.local/state/egomi/vr; empty when neither is set.
std::filesystem::path default_state_dir() {
  if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg != nullptr && *xdg == '/') {
    return std::filesystem::path(xdg) / "egomi/vr";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home == '/') {
    return std::filesystem::path(home) / ".local/state/egomi/vr";
  }
  return {};
}

std::optional<double> trigger_of(const std::optional<XrController>& c) {
  if (!c || !c->has_gamepad) return std::nullopt;
  return c->trigger;
}

}  // namespace

VrServiceConfig read_vr_config(const config::Section& s) {
  using config::Range;
  VrServiceConfig c;
  auto& o = c.server;
  o.web_dir = s.get<std::string>("web_dir", "");
  c.state_dir = s.get<std::string>("state_dir", "");
  const config::Section https = s.optional_child("https");
  o.https_enabled = https.get<bool>("enabled", true);
  o.https_host = https.get<std::string>("host", o.https_host);
  o.https_port = static_cast<uint16_t>(https.get<int>("port", o.https_port, Range{0, 65535}));
  const config::Section http = s.optional_child("http");
  o.http_enabled = http.get<bool>("enabled", true);
  o.http_port = static_cast<uint16_t>(http.get<int>("port", o.http_port, Range{0, 65535}));
  if (!o.https_enabled && !o.http_enabled) http.fail("enabled", "https and http are both disabled: nothing to serve");
  o.max_message_bytes = static_cast<std::size_t>(s.get<int>("max_message_bytes", 65536, Range{1024, 16 << 20}));
  o.ping_period_s = s.get<double>("ping_period_s", o.ping_period_s, Range{0.01, 60.0});
  o.clock_window = static_cast<std::size_t>(s.get<int>("clock_window", 32, Range{1, 4096}));
  o.idle_timeout_s = s.get<double>("idle_timeout_s", o.idle_timeout_s, Range{0.1, 3600.0});
  if (o.idle_timeout_s <= o.ping_period_s) s.fail("idle_timeout_s", "must be longer than ping_period_s");
  const config::Section dbw = s.optional_child("drive_by_wire");
  c.drive_by_wire = dbw.get<bool>("enabled", true);
  c.drive_by_wire_rate_hz = dbw.get<double>("rate_hz", 60.0, Range{50.0, 1000.0});
  c.dbw.dead_band = dbw.get<double>("dead_band", c.dbw.dead_band, Range{0.0, 0.5});
  c.dbw.timeout_s = dbw.get<double>("timeout_s", c.dbw.timeout_s, Range{0.02, 10.0});
  c.dbw.speed = dbw.get<float>("speed", c.dbw.speed, Range{0.0, 1.0});
  c.dbw.force = dbw.get<float>("force", c.dbw.force, Range{0.0, 1.0});
  return c;
}

void VrService::configure(const config::Section& section) {
  config_ = read_vr_config(section);
  dbw_ = DriveByWire(config_.dbw);
}

void VrService::drive_by_wire_loop(dds::Node& node, ShutdownSignal& shutdown) {
  auto& loop = node.health().add_loop("drive_by_wire", config_.drive_by_wire_rate_hz, 1.0);
  auto& silent_ticks = node.health().errors().counter("dbw_silent_ticks");
  auto& write_failed = node.health().errors().counter("write_failed");
  std::unique_ptr<dds::Writer<msg::GripperCommand>> writers[2];
  if (config_.drive_by_wire) {
    writers[0] = node.writer<msg::GripperCommand>(dds::topics::gripper_command("left"), dds::QosProfile::kCommand);
    writers[1] = node.writer<msg::GripperCommand>(dds::topics::gripper_command("right"), dds::QosProfile::kCommand);
  }
  uint32_t seq[2] = {0, 0};
  bool was_live = false;
  const int64_t period_ns = s_to_ns(1.0 / config_.drive_by_wire_rate_hz);
  int64_t next_ns = monotonic_ns();
  while (!shutdown.requested()) {
    const int64_t t0 = monotonic_ns();
    if (config_.drive_by_wire) {
      std::array<std::optional<SideCommand>, 2> commands;
      bool live = false;
      {
        const std::lock_guard lock(dbw_mutex_);
        live = dbw_.live(t0);
        commands = dbw_.tick(t0);
      }
      if (live != was_live) {
        if (live) spdlog::info("vr: drive-by-wire commanding the grippers from the triggers");
        else spdlog::warn("vr: page silent for more than {} s: drive-by-wire stopped commanding", config_.dbw.timeout_s);
        was_live = live;
      }
      if (!live) silent_ticks.increment();
      for (std::size_t i = 0; i < 2; ++i) {
        if (!commands[i]) continue;
        msg::GripperCommand g;
        g.stamp_ns(commands[i]->stamp_ns);
        g.seq(seq[i]++);
        g.closure(commands[i]->closure);
        g.speed(config_.dbw.speed);
        g.force(config_.dbw.force);
        g.reactivate(false);
        if (!writers[i]->write(g)) write_failed.increment();
      }
    }
    loop.record(ns_to_s(monotonic_ns() - t0));
    next_ns += period_ns;
    const int64_t now_ns = monotonic_ns();
    if (next_ns < now_ns) next_ns = now_ns;  // a late tick is not made up with a burst
    shutdown.wait_for(ns_to_s(next_ns - now_ns));
  }
}

int VrService::run(dds::Node& node, ShutdownSignal& shutdown) {
  VrServerOptions options = config_.server;
  if (options.web_dir.empty()) options.web_dir = default_web_dir();
  if (!std::filesystem::is_regular_file(options.web_dir / "index.html")) {
    spdlog::critical("vr: no index.html in web_dir {} (install the page or set web_dir)", options.web_dir.string());
    return 1;
  }
  if (options.https_enabled) {
    const std::filesystem::path dir = config_.state_dir.empty() ? default_state_dir() : config_.state_dir;
    if (dir.empty()) {
      spdlog::critical("vr: no state_dir for the certificate (set state_dir, $XDG_STATE_HOME or $HOME)");
      return 1;
    }
    try {
      const auto cert = SelfSignedCertificate::load_or_create(dir, SelfSignedCertificate::host_names());
      spdlog::info("vr: {} certificate {} (SHA-256 {})", cert.created() ? "made a new" : "reusing the",
                   cert.cert_file().string(), cert.sha256());
      options.cert_file = cert.cert_file();
      options.key_file = cert.key_file();
    } catch (const std::runtime_error& e) {
      spdlog::critical("{}", e.what());
      return 1;
    }
  }

  auto frame_writer = node.writer<msg::VrFrame>(std::string(dds::topics::kVrFrame), dds::QosProfile::kSensor);
  auto& health = node.health();
  auto& frames_loop = health.add_loop("frames", 0.0, 0.0);
  auto& bad_pose = health.errors().counter("bad_pose");
  auto& write_failed = health.errors().counter("write_failed");
  auto& before_offset = health.errors().counter("frames_before_clock_offset");
  uint32_t seq = 0;
  VrServer server(options, health.errors(), [&](const PageFrame& frame, const FrameTiming& timing) {
    msg::VrFrame m;
    try {
      m = to_vr_frame(frame, timing, seq);
    } catch (const math::MathError& e) {
      bad_pose.increment();
      spdlog::debug("vr: frame {} rejected: {}", frame.seq, e.what());
      return;
    }
    ++seq;
    if (!timing.offset_measured) before_offset.increment();
    if (!frame_writer->write(m)) write_failed.increment();
    {
      const std::lock_guard lock(dbw_mutex_);
      dbw_.on_frame(trigger_of(frame.left), trigger_of(frame.right), timing.stamp_ns, monotonic_ns());
    }
    frames_loop.record(ns_to_s(realtime_ns() - timing.stamp_ns));
  });
  try {
    server.start();
  } catch (const std::runtime_error& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
  // On stdout, for the operator and for tests that bind port 0.
  if (options.https_enabled) std::printf("capture_vr: serving https://%s:%u/\n", options.https_host.c_str(),
                                          static_cast<unsigned>(server.https_port()));
  if (options.http_enabled) std::printf("capture_vr: serving http://127.0.0.1:%u/\n", static_cast<unsigned>(server.http_port()));
  std::fflush(stdout);
  spdlog::info("vr: page from {}", options.web_dir.string());
  node.ready();
  try {
    drive_by_wire_loop(node, shutdown);
  } catch (const std::exception& e) {
    spdlog::critical("vr: drive-by-wire loop failed: {}", e.what());
    shutdown.request();
  }
  server.stop();
  return 0;
}

}  // namespace egomi::capture
