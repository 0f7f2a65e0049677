// The userspace CAN bus: python-can's `udp_multicast` transport (wire format in udp_wire.hpp),
// so that drivers, the motor simulator and python-can tools share one bus on a machine whose
// kernel has no CAN. IPv4 only (python-can's IPv6 multicast does not loop back over lo).
//
// Sockets (nothing leaves the host with the defaults iface=127.0.0.1, ttl=0):
//   receive socket  SO_REUSEADDR + SO_REUSEPORT (several endpoints share the port), bound to
//                   group:port, IP_MULTICAST_ALL off (only this group), member of the group
//                   on iface (ip_mreq.imr_interface). Its descriptor is fd().
//   send socket     bound to iface:0 (an ephemeral port of its own), IP_MULTICAST_IF iface,
//                   IP_MULTICAST_TTL ttl, IP_MULTICAST_LOOP on.
// Every endpoint receives what it sent; a datagram whose source address and port equal our
// send socket's (getsockname) is ours, counted in counters().own_dropped and dropped. Peers
// that send from the shared port (python-can sends from its receive socket) never collide
// with an ephemeral port.
//
// Filters are applied here, in userspace (dropped frames counted in counters().filtered).
// Datagrams that do not decode are counted in counters().malformed and by reason in rejects(),
// and skipped. FD frames from others on a bus opened without fd are dropped like python-can
// does (rejects().fd_disabled).
//
// stamp_ns of a received frame: the sender's timestamp when it sent one (python-can leaves it
// 0 unless the user set it), otherwise the kernel's receive time (SO_TIMESTAMPNS).
//
// Threading: as CanBus. send() and receive() never throw.
#pragma once

#include <netinet/in.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "services/can/bus_url.hpp"  // BusOpenError
#include "services/can/can_bus.hpp"
#include "services/can/udp_wire.hpp"
#include "services/can/unique_fd.hpp"

namespace egomi::can {

struct UdpBusOptions {
  std::string group = "239.74.163.2";  // IPv4 multicast group (224.0.0.0/4)
  uint16_t port = 43113;
  std::string iface = "127.0.0.1";  // local IPv4 address for sending and membership
  int ttl = 0;                      // IPv4 multicast TTL, 0..255 (0: never leaves the host)
  bool fd = false;                  // carry CAN-FD frames
};

// Datagrams rejected by receive(), by reason (all but fd_disabled also count as malformed).
struct UdpRejectCounters {
  std::atomic<uint64_t> not_msgpack{0};
  std::atomic<uint64_t> bad_type{0};
  std::atomic<uint64_t> bad_id{0};
  std::atomic<uint64_t> bad_length{0};
  std::atomic<uint64_t> bad_flags{0};
  std::atomic<uint64_t> truncated{0};    // larger than udp_wire::kMaxDatagramBytes
  std::atomic<uint64_t> fd_disabled{0};  // FD frame on a bus opened without fd
};

class UdpBus final : public CanBus {
 public:
  // Opens both sockets; throws BusOpenError (bus_url.hpp) naming the call and errno's text.
  // name is what name() returns (the URL); empty gives "udp:GROUP:PORT".
  explicit UdpBus(const UdpBusOptions& options, std::string name = "");

  bool send(const CanFrame& frame) override;
  RecvStatus receive(CanFrame* frame, int64_t deadline_ns) override;
  bool set_filters(std::span<const CanFilter> filters) override;
  int fd() const override { return rx_fd_.get(); }
  const std::string& name() const override { return name_; }

  const UdpBusOptions& options() const { return options_; }
  const UdpRejectCounters& rejects() const { return rejects_; }
  // The address our datagrams come from (own datagrams are recognised by it).
  const sockaddr_in& send_address() const { return tx_addr_; }

 private:
  // Handles one received datagram: true when *frame holds a frame to deliver.
  bool accept(const uint8_t* bytes, std::size_t len, const sockaddr_in& from, int64_t rx_stamp_ns,
              CanFrame* frame);

  UdpBusOptions options_;
  std::string name_;
  UniqueFd rx_fd_;
  UniqueFd tx_fd_;
  sockaddr_in group_addr_{};
  sockaddr_in tx_addr_{};
  std::vector<CanFilter> filters_;
  UdpRejectCounters rejects_;
};

}  // namespace egomi::can
