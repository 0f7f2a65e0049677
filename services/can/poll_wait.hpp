// The wait both CAN transports do when their non-blocking read found nothing: poll one
// descriptor for input until a CLOCK_MONOTONIC deadline, retrying on EINTR.
#pragma once

#include <cstdint>

namespace egomi::can {

enum class WaitResult {
  kReadable,  // input is ready (or the wait was interrupted: read again)
  kTimeout,   // the deadline passed
  kFailed,    // ppoll failed; errno holds why
  kHangup,    // the descriptor reports an error or hang-up without input
};

WaitResult wait_readable(int fd, int64_t deadline_ns);

}  // namespace egomi::can
