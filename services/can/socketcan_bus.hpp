// The SocketCAN transport: one raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) on an interface,
// classic frames or CAN-FD (CAN_RAW_FD_FRAMES), error frames enabled (CAN_RAW_ERR_FILTER with
// kErrorMask), kernel receive filters (CAN_RAW_FILTER), kernel timestamps (SO_TIMESTAMPNS),
// nonblocking with ppoll to the deadline. Raw I/O only: no protocol.
//
// Wire records: struct can_frame (CAN_MTU, 16 bytes) for classic frames, struct canfd_frame
// (CANFD_MTU, 72 bytes) for FD frames; the id's flag bits (CAN_EFF_FLAG, CAN_RTR_FLAG,
// CAN_ERR_FLAG) map to CanFrame's extended, remote and error. A record of any other size is
// counted as malformed and skipped.
//
// Error frames can be sent too (CAN_ERR_FLAG set from CanFrame::error): vcan loops them back
// to the sockets whose error mask matches, the path a controller's error frames take, which the
// simulator and the vcan tests use.
//
// The descriptor can be injected (tests use a SOCK_SEQPACKET socketpair); then no socket
// option is set, set_filters() reports the kernel's refusal, and stamp_ns falls back to the
// receive time when no SO_TIMESTAMPNS control message arrives.
//
// Threading: as CanBus. send() and receive() never throw.
#pragma once

#include <linux/can/error.h>

#include <cstdint>
#include <string>

#include "services/can/bus_url.hpp"  // BusOpenError
#include "services/can/can_bus.hpp"
#include "services/can/unique_fd.hpp"

namespace egomi::can {

// Every error class of linux/can/error.h: bus-off, controller (error-warning, error-passive,
// overflow), lost arbitration, tx timeout, protocol, transceiver, no-ack, bus error,
// restarted, error counters.
inline constexpr uint32_t kErrorMask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL |
                                       CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF |
                                       CAN_ERR_BUSERROR | CAN_ERR_RESTARTED | CAN_ERR_CNT;

class SocketCanBus final : public CanBus {
 public:
  // Opens interface (e.g. "can0", "vcan0"). With fd, CAN-FD frames are enabled and the
  // interface must have the CAN-FD MTU (72). Throws BusOpenError (bus_url.hpp) naming the
  // interface, the failing call and errno's text. name is what name() returns (the URL);
  // empty gives "socketcan:INTERFACE".
  SocketCanBus(const std::string& interface, bool fd, std::string name = "");

  // Wraps an already configured descriptor (tests); fd says whether FD records may be sent.
  SocketCanBus(UniqueFd socket, bool fd, std::string name);

  bool send(const CanFrame& frame) override;
  RecvStatus receive(CanFrame* frame, int64_t deadline_ns) override;
  bool set_filters(std::span<const CanFilter> filters) override;
  int fd() const override { return fd_.get(); }
  const std::string& name() const override { return name_; }

  bool fd_enabled() const { return fd_frames_; }

 private:

  UniqueFd fd_;
  bool fd_frames_ = false;
  std::string name_;
};

}  // namespace egomi::can
