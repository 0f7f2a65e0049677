// A policy server speaking openpi's websocket protocol (PROTOCOLS.md §1) that serves
// action chunks cut from a recorded episode, standing in for a GPU π0 server.
//
// Per connection: HTTP GET /healthz answers 200 "OK" without upgrading; an upgrade gets
// the metadata frame, then one binary reply per binary request. Inference is serialized
// across connections (one mutex), as in openpi. Any error handling a request (bad msgpack,
// no state) sends the traceback as a text frame and closes with 1011, like openpi; the
// server keeps accepting.
//
// Modes: kReplay serves the chunk at frame floor((t - t_first_request) * fps) (looping);
// kNearest serves the chunk following the frame whose relative state is nearest the
// request's state. Each reply waits latency +- uniform jitter first.
//
// Fault injection for tests (applies from request number fault_after on, counted across
// connections): NaN actions, wrong shape, wrong dtype, truncated msgpack, str keys, a
// traceback + close 1011, or slow replies for the first slow_first requests.
//
// Threading: run() accepts on the calling thread, one thread per connection. An observer set
// with on_request() (tests: what did the gateway send?) is called with every request's
// bytes under the inference mutex, before the reply is made.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "policy_gateway/episode.hpp"

namespace egomi::gateway {

enum class ReplayMode { kReplay, kNearest };
enum class ReplayFault { kNone, kNan, kWrongShape, kWrongDtype, kTruncated, kStringKeys, kError1011 };

struct ReplayOptions {
  std::string host = "127.0.0.1";
  uint16_t port = 8000;                // 0: any free port (printed on stdout)
  ReplayMode mode = ReplayMode::kReplay;
  int horizon = 40;
  bool float64 = false;                // actions as <f8 instead of <f4
  double latency_ms = 40.0;
  double jitter_ms = 5.0;
  uint32_t seed = 1;
  std::string state_key = "state";
  ReplayFault fault = ReplayFault::kNone;
  uint64_t fault_after = 0;
  uint64_t slow_first = 0;             // the first N requests wait slow_ms instead
  double slow_ms = 0.0;
};

ReplayFault parse_replay_fault(const std::string& text);  // throws std::invalid_argument

class ReplayServer {
 public:
  ReplayServer(ReplayOptions options, Episode episode);
  // Binds and listens; returns the bound port. Throws std::runtime_error with errno text.
  uint16_t listen();
  // Accepts until stop_requested() returns true (checked every 50 ms), then closes every
  // connection and joins their threads.
  void run(const std::function<bool()>& stop_requested);
  uint64_t requests_served() const { return requests_.load(); }
  // Set before run(); the view is valid only during the call.
  void on_request(std::function<void(std::string_view request)> observer) { observer_ = std::move(observer); }

 private:
  void session(int fd);
  std::string reply_for(std::string_view request, int64_t t_ns);

  ReplayOptions options_;
  Episode episode_;
  int listen_fd_ = -1;
  std::mutex inference_mutex_;
  std::function<void(std::string_view)> observer_;
  std::atomic<uint64_t> requests_{0};
  int64_t first_request_ns_ = 0;
  double prev_total_ms_ = -1.0;
  uint64_t rng_state_;
  std::mutex sessions_mutex_;
  std::set<int> open_fds_;
  std::vector<std::thread> threads_;
};

}  // namespace egomi::gateway
