// The transports' shared error recording and wait-for-input step (can_bus.hpp).
#include "services/can/can_bus.hpp"

#include <cerrno>
#include <cstring>

#include "services/can/poll_wait.hpp"

namespace egomi::can {

void CanBus::fail(const char* what, int err) { last_error_ = name() + ": " + what + ": " + std::strerror(err); }

std::optional<RecvStatus> CanBus::wait_after_empty_read(int fd, int read_errno, int64_t deadline_ns) {
  if (read_errno == EINTR) return std::nullopt;
  if (read_errno != EAGAIN && read_errno != EWOULDBLOCK) {
    fail("recvmsg", read_errno);
    counters_.receive_errors.fetch_add(1, std::memory_order_relaxed);
    return RecvStatus::kError;
  }
  switch (wait_readable(fd, deadline_ns)) {
    case WaitResult::kReadable:
      return std::nullopt;
    case WaitResult::kTimeout:
      return RecvStatus::kTimeout;
    case WaitResult::kFailed:
      fail("ppoll", errno);
      break;
    case WaitResult::kHangup:
      last_error_ = name() + ": socket reports an error or hang-up (interface down?)";
      break;
  }
  counters_.receive_errors.fetch_add(1, std::memory_order_relaxed);
  return RecvStatus::kError;
}

}  // namespace egomi::can
