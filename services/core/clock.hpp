// Clocks of the stack: stamps that cross processes are CLOCK_REALTIME nanoseconds;
// loops measure with CLOCK_MONOTONIC (docs/architecture.md, "Time").
#pragma once

#include <cerrno>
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

// Sleeps until CLOCK_MONOTONIC reaches t_mono_ns (at once if it has), through signals: the
// absolute deadline of a periodic loop, which does not drift with the time each cycle takes.
inline void sleep_until_monotonic_ns(int64_t t_mono_ns) {
  const timespec ts{static_cast<time_t>(t_mono_ns / 1'000'000'000), static_cast<long>(t_mono_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

inline double ns_to_s(int64_t ns) { return static_cast<double>(ns) * 1e-9; }
inline int64_t s_to_ns(double s) { return static_cast<int64_t>(s * 1e9); }

}  // namespace egomi
