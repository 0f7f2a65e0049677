// SocketCAN raw-socket transport (socketcan_bus.hpp).
#include "services/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <vector>

#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"

namespace egomi::can {

namespace {

[[noreturn]] void throw_open(const std::string& bus, const std::string& what, int err) {
  throw BusOpenError(bus + ": " + what + ": " + std::strerror(err));
}

}  // namespace

SocketCanBus::SocketCanBus(const std::string& interface, bool fd, std::string name)
    : fd_frames_(fd), name_(std::move(name)) {
  if (name_.empty()) {
    name_ = "socketcan:" + interface;
  }
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw BusOpenError(name_ + ": interface name \"" + interface + "\" must have 1.." +
                       std::to_string(IFNAMSIZ - 1) + " characters");
  }
  fd_.reset(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!fd_) {
    const int err = errno;
    throw_open(name_,
               std::string("socket(PF_CAN, SOCK_RAW, CAN_RAW)") +
                   (err == EAFNOSUPPORT ? " (this kernel has no CAN support)" : ""),
               err);
  }
  const int s = fd_.get();
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface.c_str(), interface.size());
  if (::ioctl(s, SIOCGIFINDEX, &ifr) != 0) {
    throw_open(name_, "no CAN interface \"" + interface + "\" (SIOCGIFINDEX)", errno);
  }
  const int ifindex = ifr.ifr_ifindex;
  if (fd) {
    if (::ioctl(s, SIOCGIFMTU, &ifr) != 0) {
      throw_open(name_, "SIOCGIFMTU on " + interface, errno);
    }
    if (ifr.ifr_mtu < static_cast<int>(CANFD_MTU)) {
      throw BusOpenError(name_ + ": fd=true but " + interface + " has MTU " +
                         std::to_string(ifr.ifr_mtu) + ", not CAN-FD's " +
                         std::to_string(CANFD_MTU) + " (ip link set " + interface + " mtu 72)");
    }
    const int on = 1;
    if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      throw_open(name_, "setsockopt(CAN_RAW_FD_FRAMES)", errno);
    }
  }
  const can_err_mask_t err_mask = kErrorMask;
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    throw_open(name_, "setsockopt(CAN_RAW_ERR_FILTER)", errno);
  }
  const int on = 1;
  if (::setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    throw_open(name_, "setsockopt(SO_TIMESTAMPNS)", errno);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    throw_open(name_, "bind to " + interface, errno);
  }
}

SocketCanBus::SocketCanBus(UniqueFd socket, bool fd, std::string name)
    : fd_(std::move(socket)), fd_frames_(fd), name_(std::move(name)) {}

bool SocketCanBus::send(const CanFrame& frame) {
  const char* problem = nullptr;
  if (frame.fd && !fd_frames_) {
    problem = "CAN-FD frame on a bus opened without fd (add ?fd=true to the URL)";
  } else if (!valid_length(frame.fd, frame.len)) {
    problem = "length not valid for the frame's kind";
  } else if (frame.id > (frame.extended ? kExtendedIdMask : kStandardIdMask) && !frame.error) {
    problem = "id out of range for its kind";
  } else if ((frame.remote && frame.fd) || (!frame.fd && (frame.brs || frame.esi))) {
    problem = "contradicting flags (remote FD frame, BRS/ESI without FD)";
  }
  if (problem != nullptr) {
    last_error_ = name_ + ": cannot send " + to_string(frame) + ": " + problem;
    counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  canid_t can_id = 0;
  if (frame.error) {
    can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if (frame.extended) {
    can_id = (frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    can_id = frame.id & CAN_SFF_MASK;
  }
  if (frame.remote) {
    can_id |= CAN_RTR_FLAG;
  }
  canfd_frame record{};
  record.can_id = can_id;
  record.len = frame.len;
  std::size_t size = CAN_MTU;
  if (frame.fd) {
    size = CANFD_MTU;
    record.flags = static_cast<uint8_t>((frame.brs ? CANFD_BRS : 0) | (frame.esi ? CANFD_ESI : 0));
    std::memcpy(record.data, frame.data.data(), frame.len);
  } else if (!frame.remote) {
    std::memcpy(record.data, frame.data.data(), frame.len);
  }
  // struct can_frame is a prefix of struct canfd_frame (same id, length and data offsets).
  for (;;) {
    const ssize_t n = ::send(fd_.get(), &record, size, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n == static_cast<ssize_t>(size)) {
      counters_.frames_sent.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      fail(errno == ENOBUFS || errno == EAGAIN ? "send (transmit queue full)" : "send", errno);
    } else {
      last_error_ = name_ + ": send: short write";
    }
    counters_.send_errors.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
}

RecvStatus SocketCanBus::receive(CanFrame* frame, int64_t deadline_ns) {
  canfd_frame record{};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  for (;;) {
    iovec iov{&record, sizeof record};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_.get(), &msg, MSG_DONTWAIT);
    if (n == 0) {
      last_error_ = name_ + ": recvmsg: end of file (socket closed)";
      counters_.receive_errors.fetch_add(1, std::memory_order_relaxed);
      return RecvStatus::kError;
    }
    if (n > 0) {
      const auto size = static_cast<std::size_t>(n);
      const bool fd_record = size == CANFD_MTU;
      if ((size != CAN_MTU && !fd_record) || (msg.msg_flags & MSG_TRUNC) != 0 ||
          record.len > (fd_record ? CANFD_MAX_DLEN : CAN_MAX_DLEN) ||
          !valid_length(fd_record, record.len)) {
        counters_.malformed.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      int64_t stamp_ns = 0;
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          stamp_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
        }
      }
      CanFrame out;
      const canid_t id = record.can_id;
      out.error = (id & CAN_ERR_FLAG) != 0;
      out.extended = !out.error && (id & CAN_EFF_FLAG) != 0;
      out.remote = !out.error && (id & CAN_RTR_FLAG) != 0;
      if (out.error) {
        out.id = id & CAN_ERR_MASK;
      } else {
        out.id = out.extended ? (id & CAN_EFF_MASK) : (id & CAN_SFF_MASK);
      }
      out.fd = fd_record;
      out.brs = fd_record && (record.flags & CANFD_BRS) != 0;
      out.esi = fd_record && (record.flags & CANFD_ESI) != 0;
      out.len = record.len;
      if (!out.remote) {
        std::memcpy(out.data.data(), record.data, record.len);
      }
      out.stamp_ns = stamp_ns != 0 ? stamp_ns : realtime_ns();
      *frame = out;
      counters_.frames_received.fetch_add(1, std::memory_order_relaxed);
      return RecvStatus::kFrame;
    }
    if (const auto status = wait_after_empty_read(fd_.get(), errno, deadline_ns)) return *status;
  }
}

bool SocketCanBus::set_filters(std::span<const CanFilter> filters) {
  std::vector<can_filter> kernel;
  kernel.reserve(filters.empty() ? 1 : filters.size());
  if (filters.empty()) {
    kernel.push_back({0, 0});  // pass everything (an empty kernel list would pass nothing)
  }
  for (const CanFilter& f : filters) {
    can_filter k{};
    if (f.extended) {
      k.can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
      k.can_mask = (f.mask & CAN_EFF_MASK) | CAN_EFF_FLAG;
    } else {
      k.can_id = f.id & CAN_SFF_MASK;
      k.can_mask = (f.mask & CAN_SFF_MASK) | CAN_EFF_FLAG;
    }
    kernel.push_back(k);
  }
  if (::setsockopt(fd_.get(), SOL_CAN_RAW, CAN_RAW_FILTER, kernel.data(),
                   static_cast<socklen_t>(kernel.size() * sizeof(can_filter))) != 0) {
    fail("setsockopt(CAN_RAW_FILTER)", errno);
    return false;
  }
  return true;
}

}  // namespace egomi::can
