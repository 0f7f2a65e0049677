// Decodes SocketCAN error frames (linux/can/error.h layout, which the userspace bus carries
// unchanged) into named conditions, so the motor chain can count bus-off, error-passive and
// lost arbitration instead of letting them vanish. Pure: no I/O.
#pragma once

#include <string>

#include "services/can/can_frame.hpp"

namespace egomi::can {

struct CanErrorInfo {
  bool tx_timeout = false;        // CAN_ERR_TX_TIMEOUT
  bool lost_arbitration = false;  // CAN_ERR_LOSTARB
  bool controller = false;        // CAN_ERR_CRTL (details below)
  bool protocol = false;          // CAN_ERR_PROT
  bool transceiver = false;       // CAN_ERR_TRX
  bool no_ack = false;            // CAN_ERR_ACK
  bool bus_off = false;           // CAN_ERR_BUSOFF
  bool bus_error = false;         // CAN_ERR_BUSERROR
  bool restarted = false;         // CAN_ERR_RESTARTED
  bool error_warning = false;     // controller: rx or tx warning level
  bool error_passive = false;     // controller: rx or tx passive
  bool rx_overflow = false;       // controller: rx buffer overflow
};

// Requires frame.error; the result of a data frame is all false.
CanErrorInfo decode_error_frame(const CanFrame& frame);

// "bus-off, error-passive" for logs; "none" when nothing is set.
std::string to_string(const CanErrorInfo& info);

}  // namespace egomi::can
