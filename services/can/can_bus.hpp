// The one interface the drivers and the motor simulator use to talk on a CAN bus, whatever
// carries it: SocketCAN (socketcan_bus.hpp) or the userspace bus that speaks python-can's
// udp_multicast format (udp_bus.hpp). open_bus() (bus_url.hpp) picks one from a URL.
//
// Threading: one thread sends and receives on a bus (the chain's control thread, or the
// simulator's); the counters may be read from any thread. No method throws after
// construction: a failing system call is reported in the return value and by last_error(),
// with errno's text, so a control loop can count it and carry on.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "services/can/can_frame.hpp"

namespace egomi::can {

// A receive filter in SocketCAN's sense: a frame passes when (frame_id & mask) == (id & mask),
// compared on the 11- or 29-bit id and on the extended flag. Error frames are not filtered
// (they are enabled separately and always delivered).
struct CanFilter {
  uint32_t id = 0;
  uint32_t mask = kStandardIdMask;
  bool extended = false;
};

enum class RecvStatus {
  kFrame,    // *frame holds a data, remote or error frame
  kTimeout,  // nothing arrived before the deadline
  kError,    // the transport failed; last_error() says how
};

struct BusCounters {
  std::atomic<uint64_t> frames_sent{0};
  std::atomic<uint64_t> frames_received{0};  // frames delivered by receive(), error frames included
  std::atomic<uint64_t> send_errors{0};      // send() returned false
  std::atomic<uint64_t> receive_errors{0};   // receive() returned kError
  std::atomic<uint64_t> malformed{0};        // datagrams or frames the transport could not parse
  std::atomic<uint64_t> filtered{0};         // frames dropped by the receive filters
  std::atomic<uint64_t> own_dropped{0};      // own datagrams seen again on the userspace bus
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  // Queues one frame on the bus. False when it could not (full queue, interface down,
  // frame kind the bus does not carry); last_error() says why.
  virtual bool send(const CanFrame& frame) = 0;

  // Waits until deadline_ns (CLOCK_MONOTONIC) for one frame that passes the filters. A
  // deadline in the past polls once without blocking.
  virtual RecvStatus receive(CanFrame* frame, int64_t deadline_ns) = 0;

  // Replaces the receive filters; an empty list passes every frame.
  virtual bool set_filters(std::span<const CanFilter> filters) = 0;

  // A descriptor that polls readable when receive() has something (for a poll loop).
  virtual int fd() const = 0;

  // The URL the bus was opened from, for logs and health.
  virtual const std::string& name() const = 0;

  const std::string& last_error() const { return last_error_; }
  const BusCounters& counters() const { return counters_; }

 protected:
  CanBus() = default;
  // Records a failed system call in last_error(): "<name>: <what>: <errno text>".
  void fail(const char* what, int err);
  // After a non-blocking read of fd failed with read_errno: nullopt when the caller should
  // read again (EINTR, or input arrived), otherwise what receive() returns (kTimeout, or
  // kError recorded in last_error() and counted in receive_errors).
  std::optional<RecvStatus> wait_after_empty_read(int fd, int read_errno, int64_t deadline_ns);

  std::string last_error_;
  BusCounters counters_;
};

}  // namespace egomi::can
