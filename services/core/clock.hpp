// Clocks of the stack: stamps that cross processes are CLOCK_REALTIME nanoseconds;
// loops measure with CLOCK_MONOTONIC (docs/architecture.md, "Time").
#pragma once

#include <cstdint>
#include <ctime>

namespace egomi {

inline int64_t clock_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// System time in ns since the epoch: for stamps on messages.
inline int64_t realtime_ns() { return clock_ns(CLOCK_REALTIME); }

// Monotonic time in ns: for loop periods, timeouts and latencies within one process.
inline int64_t monotonic_ns() { return clock_ns(CLOCK_MONOTONIC); }

inline double ns_to_s(int64_t ns) { return static_cast<double>(ns) * 1e-9; }
inline int64_t s_to_ns(double s) { return static_cast<int64_t>(s * 1e9); }

}  // namespace egomi
