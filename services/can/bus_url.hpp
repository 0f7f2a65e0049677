// Opens a CanBus from the URL in a service's config, so that every driver and the simulator
// run on either transport without a code change:
//
//   socketcan:can0                 SocketCAN, classic frames
//   socketcan:vcan0?fd=true        SocketCAN with CAN-FD frames enabled
//   udp:                           userspace bus, python-can's default group 239.74.163.2:43113
//   udp:239.74.163.7:43200         userspace bus on another group and port
//   udp:...?iface=127.0.0.1&ttl=0  interface for sending and membership, multicast TTL
//                                  (defaults: 127.0.0.1 and 0, so nothing leaves the host)
//   udp:...?fd=true                accept and send CAN-FD frames
//
// Throws BusUrlError (what(): the URL, the part that is wrong, what was expected) on a
// malformed URL, and BusOpenError (with errno's text) when the transport cannot be opened:
// both happen at start-up, never in a control loop.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "services/can/can_bus.hpp"

namespace egomi::can {

class BusUrlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BusOpenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::unique_ptr<CanBus> open_bus(std::string_view url);

// The parts of a URL as open_bus() reads them, with the defaults filled in (for tests, tools
// and logs). Throws BusUrlError as open_bus() does; opens nothing.
struct BusUrlParts {
  enum class Transport { kSocketCan, kUdp };
  Transport transport = Transport::kUdp;
  std::string interface;               // socketcan: the interface name
  std::string group = "239.74.163.2";  // udp: IPv4 multicast group
  uint16_t port = 43113;               // udp
  std::string iface = "127.0.0.1";     // udp: local IPv4 address for sending and membership
  int ttl = 0;                         // udp: multicast TTL 0..255
  bool fd = false;                     // both: CAN-FD frames
};
BusUrlParts parse_bus_url(std::string_view url);

}  // namespace egomi::can
