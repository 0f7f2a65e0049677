// Frame builders shared by the simulator's unit tests (classic frames built by hand, so the
// model tests need no transport library).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>

#include "services/can/can_frame.hpp"
#include "services/dm/dm_protocol.hpp"

namespace egomi::can::dm::test {

inline CanFrame frame_of(uint32_t id, std::span<const uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(std::min<std::size_t>(bytes.size(), kClassicMaxLen));
  std::copy_n(bytes.begin(), f.len, f.data.begin());
  return f;
}

inline CanFrame mit_frame(uint32_t id, const MitCommand& c, const MotorLimits& limits) {
  const Payload p = encode_mit(c, limits);
  return frame_of(id, p);
}

inline CanFrame special_frame(uint32_t id, Special s) {
  const Payload p = encode_special(s);
  return frame_of(id, p);
}

inline CanFrame register_frame(const RegisterMessage& m) {
  const Payload p = encode_register(m);
  return frame_of(kRegisterId, p);
}

inline std::span<const uint8_t, 8> eight(const Payload& p) { return std::span<const uint8_t, 8>(p.data(), 8); }
inline std::span<const uint8_t, 8> eight(const CanFrame& f) { return std::span<const uint8_t, 8>(f.data.data(), 8); }

constexpr int64_t kMs = 1'000'000;
constexpr int64_t kUs = 1'000;

}  // namespace egomi::can::dm::test
