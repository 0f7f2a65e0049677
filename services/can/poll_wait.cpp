// wait_readable (poll_wait.hpp).
#include "services/can/poll_wait.hpp"

#include <poll.h>

#include <cerrno>
#include <ctime>

#include "services/core/clock.hpp"

namespace egomi::can {

WaitResult wait_readable(int fd, int64_t deadline_ns) {
  const int64_t remaining_ns = deadline_ns - monotonic_ns();
  if (remaining_ns <= 0) return WaitResult::kTimeout;
  pollfd pfd{fd, POLLIN, 0};
  const timespec wait{static_cast<time_t>(remaining_ns / 1'000'000'000),
                      static_cast<long>(remaining_ns % 1'000'000'000)};
  const int ready = ::ppoll(&pfd, 1, &wait, nullptr);
  if (ready < 0) return errno == EINTR ? WaitResult::kReadable : WaitResult::kFailed;
  if (ready > 0 && (pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0 && (pfd.revents & POLLIN) == 0) {
    return WaitResult::kHangup;
  }
  return WaitResult::kReadable;
}

}  // namespace egomi::can
