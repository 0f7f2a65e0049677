// Decoding of SocketCAN error frames (can_error.hpp), following linux/can/error.h: the error
// classes are bits of the id, data[1] holds the controller status when CAN_ERR_CRTL is set.
#include "services/can/can_error.hpp"

#include <linux/can/error.h>

namespace egomi::can {

CanErrorInfo decode_error_frame(const CanFrame& frame) {
  CanErrorInfo info;
  if (!frame.error) {
    return info;
  }
  const uint32_t cls = frame.id;
  info.tx_timeout = (cls & CAN_ERR_TX_TIMEOUT) != 0;
  info.lost_arbitration = (cls & CAN_ERR_LOSTARB) != 0;
  info.controller = (cls & CAN_ERR_CRTL) != 0;
  info.protocol = (cls & CAN_ERR_PROT) != 0;
  info.transceiver = (cls & CAN_ERR_TRX) != 0;
  info.no_ack = (cls & CAN_ERR_ACK) != 0;
  info.bus_off = (cls & CAN_ERR_BUSOFF) != 0;
  info.bus_error = (cls & CAN_ERR_BUSERROR) != 0;
  info.restarted = (cls & CAN_ERR_RESTARTED) != 0;
  if (info.controller && frame.len > 1) {
    const uint8_t status = frame.data[1];
    info.error_warning = (status & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    info.error_passive = (status & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    info.rx_overflow = (status & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
  }
  return info;
}

std::string to_string(const CanErrorInfo& info) {
  std::string out;
  const auto add = [&out](bool set, const char* name) {
    if (!set) return;
    if (!out.empty()) out += ", ";
    out += name;
  };
  add(info.bus_off, "bus-off");
  add(info.error_passive, "error-passive");
  add(info.error_warning, "error-warning");
  add(info.rx_overflow, "rx-overflow");
  // "controller" alone only when no controller detail says more.
  add(info.controller && !info.error_passive && !info.error_warning && !info.rx_overflow,
      "controller");
  add(info.lost_arbitration, "lost-arbitration");
  add(info.no_ack, "no-ack");
  add(info.bus_error, "bus-error");
  add(info.protocol, "protocol");
  add(info.transceiver, "transceiver");
  add(info.tx_timeout, "tx-timeout");
  add(info.restarted, "restarted");
  return out.empty() ? "none" : out;
}

}  // namespace egomi::can
