// CanFrame helpers (can_frame.hpp): building a classic frame, length rules, log text.
#include "services/can/can_frame.hpp"

#include <cstdio>
#include <cstdlib>

namespace egomi::can {

CanFrame make_frame(uint32_t id, std::span<const uint8_t> bytes) {
  if (id > kStandardIdMask || bytes.size() > kClassicMaxLen) {
    // A programming error in the caller: the frame it asks for does not exist.
    std::fprintf(stderr, "egomi::can::make_frame: id 0x%x (max 0x7ff) with %zu bytes (max 8)\n", id,
                 bytes.size());
    std::abort();
  }
  CanFrame frame;
  frame.id = id;
  frame.len = static_cast<uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    frame.data[i] = bytes[i];
  }
  return frame;
}

bool valid_length(bool fd, std::size_t len) {
  if (len <= kClassicMaxLen) {
    return true;
  }
  if (!fd) {
    return false;
  }
  switch (len) {
    case 12:
    case 16:
    case 20:
    case 24:
    case 32:
    case 48:
    case 64:
      return true;
    default:
      return false;
  }
}

std::string to_string(const CanFrame& frame) {
  char buf[32];
  std::string out;
  if (frame.extended) {
    std::snprintf(buf, sizeof buf, "0x%08x", frame.id);
  } else {
    std::snprintf(buf, sizeof buf, "0x%03x", frame.id);
  }
  out += buf;
  std::snprintf(buf, sizeof buf, " [%u]", static_cast<unsigned>(frame.len));
  out += buf;
  if (frame.error) out += " ERR";
  if (frame.fd) out += " FD";
  if (frame.brs) out += " BRS";
  if (frame.esi) out += " ESI";
  if (frame.remote) {
    out += " RTR";
    return out;
  }
  const std::size_t len = frame.len < kFdMaxLen ? frame.len : kFdMaxLen;
  for (std::size_t i = 0; i < len; ++i) {
    std::snprintf(buf, sizeof buf, " %02x", static_cast<unsigned>(frame.data[i]));
    out += buf;
  }
  return out;
}

}  // namespace egomi::can
