// The userspace CAN bus over IPv4 multicast on loopback (udp_bus.hpp).
#include "services/can/udp_bus.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include "services/can/bus_url.hpp"
#include "services/can/can_filter.hpp"
#include "services/core/clock.hpp"

namespace egomi::can {

namespace {

// Past the deadline receive() still reads this many queued datagrams looking for a frame
// before it reports a timeout, so that a flood of own or malformed datagrams cannot hold it.
constexpr int kMaxReadsPastDeadline = 64;

[[noreturn]] void throw_open(const std::string& bus, const std::string& what, int err) {
  throw BusOpenError(bus + ": " + what + ": " + std::strerror(err));
}

void set_int_option(int fd, int level, int option, int value, const std::string& bus,
                    const char* what) {
  if (::setsockopt(fd, level, option, &value, sizeof value) != 0) {
    throw_open(bus, what, errno);
  }
}

std::string address_text(const sockaddr_in& addr) {
  char ip[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &addr.sin_addr, ip, sizeof ip);
  return std::string(ip) + ":" + std::to_string(ntohs(addr.sin_port));
}

}  // namespace

UdpBus::UdpBus(const UdpBusOptions& options, std::string name)
    : options_(options), name_(std::move(name)) {
  if (name_.empty()) {
    name_ = "udp:" + options_.group + ":" + std::to_string(options_.port);
  }
  in_addr group{};
  in_addr iface{};
  if (::inet_pton(AF_INET, options_.group.c_str(), &group) != 1 ||
      !IN_MULTICAST(ntohl(group.s_addr))) {
    throw BusOpenError(name_ + ": group \"" + options_.group +
                       "\" is not an IPv4 multicast address (224.0.0.0/4)");
  }
  if (::inet_pton(AF_INET, options_.iface.c_str(), &iface) != 1 ||
      iface.s_addr == htonl(INADDR_ANY)) {
    throw BusOpenError(name_ + ": iface \"" + options_.iface +
                       "\" is not a local IPv4 address (e.g. 127.0.0.1)");
  }
  if (options_.ttl < 0 || options_.ttl > 255) {
    throw BusOpenError(name_ + ": ttl " + std::to_string(options_.ttl) + " is not in 0..255");
  }
  group_addr_.sin_family = AF_INET;
  group_addr_.sin_addr = group;
  group_addr_.sin_port = htons(options_.port);

  // Receive socket: shared port, bound to the group, member on iface.
  rx_fd_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!rx_fd_) throw_open(name_, "socket(AF_INET, SOCK_DGRAM) for receiving", errno);
  const int rx = rx_fd_.get();
  set_int_option(rx, SOL_SOCKET, SO_REUSEADDR, 1, name_, "setsockopt(SO_REUSEADDR)");
  set_int_option(rx, SOL_SOCKET, SO_REUSEPORT, 1, name_, "setsockopt(SO_REUSEPORT)");
  set_int_option(rx, SOL_SOCKET, SO_TIMESTAMPNS, 1, name_, "setsockopt(SO_TIMESTAMPNS)");
  set_int_option(rx, IPPROTO_IP, IP_MULTICAST_ALL, 0, name_, "setsockopt(IP_MULTICAST_ALL)");
  if (::bind(rx, reinterpret_cast<const sockaddr*>(&group_addr_), sizeof group_addr_) != 0) {
    throw_open(name_, "bind(" + address_text(group_addr_) + ")", errno);
  }
  ip_mreq membership{};
  membership.imr_multiaddr = group;
  membership.imr_interface = iface;
  if (::setsockopt(rx, IPPROTO_IP, IP_ADD_MEMBERSHIP, &membership, sizeof membership) != 0) {
    throw_open(name_,
               "setsockopt(IP_ADD_MEMBERSHIP " + options_.group + " on " + options_.iface + ")",
               errno);
  }

  // Send socket: its own ephemeral port on iface, which identifies our datagrams.
  tx_fd_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!tx_fd_) throw_open(name_, "socket(AF_INET, SOCK_DGRAM) for sending", errno);
  const int tx = tx_fd_.get();
  if (::setsockopt(tx, IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface) != 0) {
    throw_open(name_, "setsockopt(IP_MULTICAST_IF " + options_.iface + ")", errno);
  }
  set_int_option(tx, IPPROTO_IP, IP_MULTICAST_TTL, options_.ttl, name_,
                 "setsockopt(IP_MULTICAST_TTL)");
  set_int_option(tx, IPPROTO_IP, IP_MULTICAST_LOOP, 1, name_, "setsockopt(IP_MULTICAST_LOOP)");
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr = iface;
  local.sin_port = 0;
  if (::bind(tx, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    throw_open(name_, "bind(" + options_.iface + ":0) of the send socket", errno);
  }
  socklen_t len = sizeof tx_addr_;
  if (::getsockname(tx, reinterpret_cast<sockaddr*>(&tx_addr_), &len) != 0) {
    throw_open(name_, "getsockname of the send socket", errno);
  }
}

bool UdpBus::send(const CanFrame& frame) {
  const char* problem = nullptr;
  if (frame.fd && !options_.fd) {
    problem = "CAN-FD frame on a bus opened without fd (add ?fd=true to the URL)";
  } else if (!valid_length(frame.fd, frame.len) || (frame.remote && frame.len > kClassicMaxLen)) {
    problem = "length not valid for the frame's kind";
  } else if (frame.id > (frame.extended ? kExtendedIdMask : kStandardIdMask)) {
    problem = "id out of range for its kind";
  } else if ((frame.remote && (frame.fd || frame.error)) ||
             (!frame.fd && (frame.brs || frame.esi))) {
    problem = "contradicting flags (remote with FD or error, BRS/ESI without FD)";
  }
  if (problem != nullptr) {
    last_error_ = name_ + ": cannot send " + to_string(frame) + ": " + problem;
    counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const std::vector<uint8_t> bytes = udp_wire::encode(frame, ns_to_s(realtime_ns()));
  for (;;) {
    const ssize_t n = ::sendto(tx_fd_.get(), bytes.data(), bytes.size(), MSG_DONTWAIT,
                               reinterpret_cast<const sockaddr*>(&group_addr_), sizeof group_addr_);
    if (n == static_cast<ssize_t>(bytes.size())) {
      counters_.frames_sent.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      fail("sendto", errno);
    } else {
      last_error_ = name_ + ": sendto: short write";
    }
    counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
}

bool UdpBus::accept(const uint8_t* bytes, std::size_t len, const sockaddr_in& from,
                    int64_t rx_stamp_ns, CanFrame* frame) {
  if (from.sin_port == tx_addr_.sin_port && from.sin_addr.s_addr == tx_addr_.sin_addr.s_addr) {
    counters_.own_dropped.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  udp_wire::Decoded decoded;
  const udp_wire::DecodeError error = udp_wire::decode({bytes, len}, &decoded);
  if (error != udp_wire::DecodeError::kNone) {
    switch (error) {
      case udp_wire::DecodeError::kNotMsgpack:
      case udp_wire::DecodeError::kNotMap:
        rejects_.not_msgpack.fetch_add(1, std::memory_order_relaxed);
        break;
      case udp_wire::DecodeError::kBadType:
        rejects_.bad_type.fetch_add(1, std::memory_order_relaxed);
        break;
      case udp_wire::DecodeError::kBadId:
        rejects_.bad_id.fetch_add(1, std::memory_order_relaxed);
        break;
      case udp_wire::DecodeError::kBadLength:
        rejects_.bad_length.fetch_add(1, std::memory_order_relaxed);
        break;
      case udp_wire::DecodeError::kBadFlags:
      case udp_wire::DecodeError::kNone:
        rejects_.bad_flags.fetch_add(1, std::memory_order_relaxed);
        break;
    }
    counters_.malformed.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  if (decoded.frame.fd && !options_.fd) {
    rejects_.fd_disabled.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  if (!passes_filters(filters_, decoded.frame)) {
    counters_.filtered.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  *frame = decoded.frame;
  frame->stamp_ns = decoded.timestamp_s > 0.0
                        ? static_cast<int64_t>(std::llround(decoded.timestamp_s * 1e9))
                        : rx_stamp_ns;
  counters_.frames_received.fetch_add(1, std::memory_order_relaxed);
  return true;
}

RecvStatus UdpBus::receive(CanFrame* frame, int64_t deadline_ns) {
  uint8_t buffer[udp_wire::kMaxDatagramBytes];
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  int reads_past_deadline = 0;
  for (;;) {
    sockaddr_in from{};
    iovec iov{buffer, sizeof buffer};
    msghdr msg{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(rx_fd_.get(), &msg, MSG_DONTWAIT);
    if (n >= 0) {
      if ((msg.msg_flags & MSG_TRUNC) != 0) {
        rejects_.truncated.fetch_add(1, std::memory_order_relaxed);
        counters_.malformed.fetch_add(1, std::memory_order_relaxed);
      } else {
        int64_t rx_stamp_ns = 0;
        for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
          if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
            timespec ts{};
            std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
            rx_stamp_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
          }
        }
        if (rx_stamp_ns == 0) {
          rx_stamp_ns = realtime_ns();
        }
        if (accept(buffer, static_cast<std::size_t>(n), from, rx_stamp_ns, frame)) {
          return RecvStatus::kFrame;
        }
      }
      if (monotonic_ns() >= deadline_ns && ++reads_past_deadline > kMaxReadsPastDeadline) {
        return RecvStatus::kTimeout;
      }
      continue;
    }
    if (const auto status = wait_after_empty_read(rx_fd_.get(), errno, deadline_ns)) return *status;
  }
}

bool UdpBus::set_filters(std::span<const CanFilter> filters) {
  filters_.assign(filters.begin(), filters.end());
  return true;
}

}  // namespace egomi::can
