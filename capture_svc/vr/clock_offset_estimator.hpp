// Estimates the offset between the host clock (CLOCK_REALTIME, ns) and the page's
// performance clock (ms) from ping/pong exchanges, NTP-style: each exchange gives
//   t0 host send, t1 page receipt, t2 host receipt;  rtt = t2 - t0;
//   offset = (t0 + t2) / 2 - t1          (host minus page, exact for symmetric delays)
// and the estimate is the offset of the exchange with the smallest round trip among the
// last `window` exchanges (the minimum-RTT filter: queueing delay only ever adds, and the
// least-delayed exchange bounds the asymmetry error by rtt_min / 2).
//
// Threading: not thread-safe; one per websocket session, used from its I/O thread.
// Before the first accepted exchange has_estimate() is false.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

namespace egomi::capture {

class ClockOffsetEstimator {
 public:
  struct Sample {
    int64_t rtt_ns = 0;
    int64_t offset_ns = 0;   // host minus page
  };

  /// window: how many of the latest exchanges the filter looks at (>= 1).
  explicit ClockOffsetEstimator(std::size_t window = 32);

  /// Adds one exchange. t_host_sent_ns and t_host_received_ns on the host clock (ns),
  /// t_page_ms on the page clock. Returns false (and ignores it) for a negative round trip
  /// (a host clock step) or a non-finite page time.
  bool add(int64_t t_host_sent_ns, double t_page_ms, int64_t t_host_received_ns);

  bool has_estimate() const { return !samples_.empty(); }
  /// Host minus page clock (ns) of the minimum-RTT exchange in the window; 0 before any.
  int64_t offset_ns() const { return best().offset_ns; }
  /// The round trip of that exchange (ns): twice the bound on the estimate's error.
  int64_t rtt_ns() const { return best().rtt_ns; }
  /// A page time (ms) on the host clock (ns) with the current estimate.
  int64_t to_host_ns(double t_page_ms) const;
  std::size_t size() const { return samples_.size(); }
  void reset() { samples_.clear(); }

 private:
  Sample best() const;

  std::size_t window_;
  std::deque<Sample> samples_;
};

}  // namespace egomi::capture
