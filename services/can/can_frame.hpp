// One CAN or CAN-FD frame as every transport in services/can hands it over: the identifier,
// the frame's kind (extended, FD with bit-rate switch, remote, error) and its data, with the
// time it was received. The layout is ours; each transport converts at its edge (SocketCAN's
// struct canfd_frame, python-can's udp_multicast msgpack map).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace egomi::can {

inline constexpr uint32_t kStandardIdMask = 0x7FF;     // 11-bit identifiers
inline constexpr uint32_t kExtendedIdMask = 0x1FFFFFFF;  // 29-bit identifiers
inline constexpr std::size_t kClassicMaxLen = 8;
inline constexpr std::size_t kFdMaxLen = 64;

struct CanFrame {
  // For a data or remote frame the arbitration id (11 or 29 bits). For an error frame the
  // error class bits of linux/can/error.h (CAN_ERR_BUSOFF, ...), data holding the details.
  uint32_t id = 0;
  bool extended = false;
  bool fd = false;
  bool brs = false;       // FD bit-rate switch
  bool esi = false;       // FD error-state indicator
  bool remote = false;
  bool error = false;
  uint8_t len = 0;        // number of valid data bytes: 0..8 classic; 0..8,12,16,20,24,32,48,64 FD
  std::array<uint8_t, kFdMaxLen> data{};
  // Receive time, CLOCK_REALTIME ns: the kernel's timestamp on SocketCAN, the sender's
  // timestamp on the userspace bus. 0 on frames built for sending.
  int64_t stamp_ns = 0;

  std::span<const uint8_t> payload() const { return {data.data(), len}; }
};

// A classic data frame with the given 11-bit id and bytes (at most 8).
CanFrame make_frame(uint32_t id, std::span<const uint8_t> bytes);

// True when len is a length the frame's kind can carry.
bool valid_length(bool fd, std::size_t len);

// "0x011 [8] 01 7f ff ..." for logs and test messages.
std::string to_string(const CanFrame& frame);

}  // namespace egomi::can
