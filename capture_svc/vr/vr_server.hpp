// The VR page server (Boost.Beast over Asio): serves the WebXR page's static files and
// takes the page's pose stream on a websocket at /ws, over
//   - HTTPS + WSS on https_host:https_port with a certificate file pair (the headset on the
//     LAN; WebXR needs a secure context), and
//   - plain HTTP + WS bound to 127.0.0.1:http_port (the headset over `adb reverse`, or a
//     browser on this host: localhost is a secure context too).
// Either may be disabled; port 0 binds a free port (see http_port() / https_port()).
//
// Per websocket session: a ping {type:"ping", t_host_ns} on open and every ping_period_s;
// pongs feed that session's ClockOffsetEstimator; each frame is handed to the frame
// handler with its receive stamp (CLOCK_REALTIME, taken as the read completes) and the
// session's clock offset. One page drives at a time: a new session supersedes the previous
// one, which is closed with 1008 "superseded by a newer page"; frames of a superseded
// session are dropped.
//
// Faults, counted by reason on `counters` (see README.md for the list), never fatal: a
// message that is not valid protocol gets an {type:"error"} reply and the session goes on;
// a message above max_message_bytes closes the session with 1009 (too big); a binary
// message gets an error reply; an unknown path gets 404; a failed TLS handshake (the
// browser refusing the self-signed certificate) is counted and closed. An exception from
// the frame handler is caught and counted.
//
// Threading: one I/O thread (started by start()) runs every session; the frame handler is
// called on it, one frame at a time, and must not block. start() and stop() from one thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "capture_svc/vr/vr_frame_converter.hpp"
#include "capture_svc/vr/vr_protocol.hpp"
#include "services/core/error_counters.hpp"

namespace egomi::capture {

struct VrServerOptions {
  bool https_enabled = true;
  std::string https_host = "0.0.0.0";      // IPv4 or IPv6 literal
  uint16_t https_port = 8443;
  std::filesystem::path cert_file;         // PEM, required when https_enabled
  std::filesystem::path key_file;
  bool http_enabled = true;                // always bound to 127.0.0.1
  uint16_t http_port = 8080;
  std::filesystem::path web_dir;           // index.html and the scripts
  std::size_t max_message_bytes = 65536;   // larger websocket messages close the session (1009)
  double ping_period_s = 0.5;
  std::size_t clock_window = 32;           // pongs the minimum-RTT filter looks at
  double idle_timeout_s = 10.0;            // a silent websocket (no frames, pongs or pong frames) closes
};

class VrServer {
 public:
  using FrameHandler = std::function<void(const PageFrame& frame, const FrameTiming& timing)>;

  /// counters must outlive the server.
  VrServer(VrServerOptions options, ErrorCounters& counters, FrameHandler on_frame);
  ~VrServer();  // stop()
  VrServer(const VrServer&) = delete;
  VrServer& operator=(const VrServer&) = delete;

  /// Loads the certificate, binds and listens, then starts the I/O thread. Throws
  /// std::runtime_error naming the address or file and the reason (errno / OpenSSL text).
  void start();
  /// Closes the listeners and every session and joins the I/O thread. Idempotent.
  void stop();

  uint16_t http_port() const;   // bound port, 0 when disabled or not started
  uint16_t https_port() const;

  /// Sessions opened so far (any thread).
  uint64_t sessions() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace egomi::capture
