// Pure encode and decode of one CAN frame as python-can's `udp_multicast` datagram
// (Debian python3-can 4.1, can/interfaces/udp_multicast/utils.py; PROTOCOLS.md §9). No I/O.
//
// A datagram is one msgpack map (bin type on). We write the eleven keys in python-can's
// order, with the encodings python's msgpack picks (so the bytes equal pack_message()'s):
//
//   key                    type we write      meaning
//   timestamp              float 64           sender's time, CLOCK_REALTIME s
//   arbitration_id         uint (smallest)    11/29-bit id; error class bits for error frames
//   is_extended_id         bool               always written (python-can defaults it to true)
//   is_remote_frame        bool
//   is_error_frame         bool
//   channel                nil
//   dlc                    uint               data length in bytes (python-can's meaning);
//                                             equals len(data) except remote frames
//   data                   bin                payload; empty for remote frames
//   is_fd                  bool
//   bitrate_switch         bool
//   error_state_indicator  bool
//
// Decoding follows python-can's Message(check=True) defaults and rules: a missing key takes
// python-can's default (is_extended_id true, dlc = len(data)), unknown keys are ignored, and
// a datagram is rejected (with the reason) when it is not exactly one msgpack map, a value has
// the wrong type, the id is out of range for its kind, dlc differs from the data length, the
// length is not one the frame's kind carries (stricter than python-can for FD: 0..8, 12, 16,
// 20, 24, 32, 48, 64 only), or the flags contradict each other (remote with FD or error,
// bit-rate switch or ESI on a classic frame).
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "services/can/can_frame.hpp"

namespace egomi::can::udp_wire {

// Largest datagram we expect (an FD frame encodes to about 230 bytes).
inline constexpr std::size_t kMaxDatagramBytes = 4096;

// Encodes frame with the given sender timestamp (CLOCK_REALTIME s). The frame must be
// valid (valid_length, id in range); the caller checks it first.
std::vector<uint8_t> encode(const CanFrame& frame, double timestamp_s);

enum class DecodeError {
  kNone,
  kNotMsgpack,  // not exactly one well-formed msgpack object (or trailing bytes)
  kNotMap,      // well-formed, but not a map with string keys
  kBadType,     // a known key holds a value of the wrong type
  kBadId,       // arbitration_id out of range for standard / extended ids
  kBadLength,   // dlc differs from the data length, or is not a valid length
  kBadFlags,    // remote with FD or error; BRS or ESI without FD
};

std::string_view to_string(DecodeError error);

struct Decoded {
  CanFrame frame;            // stamp_ns left 0
  double timestamp_s = 0.0;  // the sender's timestamp; 0 when absent or not finite/positive
};

// Decodes one datagram into *out. Never throws.
DecodeError decode(std::span<const uint8_t> datagram, Decoded* out);

}  // namespace egomi::can::udp_wire
