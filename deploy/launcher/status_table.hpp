// The table `egomi_status` prints: one row per service seen on `health`, LOST when its latest
// health is older than stale_s. Pure: records in, text out (no DDS here).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace egomi::launch {

struct LoopRecord {
  std::string name;
  double rate_hz = 0.0;
  double target_rate_hz = 0.0;
  double latency_p99_ms = 0.0;
};

// The latest health of one service instance (service@host).
struct HealthRecord {
  std::string service;
  std::string host;
  int64_t pid = 0;
  std::string state;          // lifecycle name: ACTIVE, INACTIVE, ERROR, ...
  double uptime_s = 0.0;
  std::vector<LoopRecord> loops;
  uint64_t error_total = 0;   // sum of every error counter
  std::string top_error;      // the largest counter's reason ("" when none)
  uint64_t top_error_count = 0;
  std::string message;
  int64_t received_ns = 0;    // CLOCK_MONOTONIC at reception
};

// The state shown: record.state, or LOST when now - received > stale_s.
std::string shown_state(const HealthRecord& r, int64_t now_ns, double stale_s);

// Header plus one line per record (sorted by service, then host). Widths fit the content.
std::string format_status_table(const std::vector<HealthRecord>& records, int64_t now_ns, double stale_s);

}  // namespace egomi::launch
