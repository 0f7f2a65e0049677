// How long a frame occupies a CAN bus, and the bus's timeline: the simulator serialises
// every frame it sees or sends on one monotonic timeline so that replies go out no earlier
// than a real bus would carry them and rates measured through the simulator are honest.
//
// Bits of a classic data frame (ISO 11898-1), with n data bytes:
//   standard id: SOF 1, id 11, RTR 1, IDE 1, r0 1, DLC 4, data 8n, CRC 15   (34 + 8n stuffable)
//   extended id: SOF 1, id 11, SRR 1, IDE 1, id 18, RTR 1, r1 1, r0 1, DLC 4, data 8n, CRC 15
//                                                                          (54 + 8n stuffable)
//   then CRC delimiter 1, ACK slot 1, ACK delimiter 1, EOF 7, intermission 3 (13, never stuffed)
// Stuff bits: after five equal bits in the stuffable part the transmitter inserts one of the
// opposite level (it counts towards the next run).
//   kExact      stuffs the frame's real bit stream (id, DLC, data and its CRC-15): what a
//               controller would put on the wire. The default.
//   kNominal    no stuff bits: 47 + 8n (111 bits, 111 µs at 1 Mbit/s, for 8 bytes).
//   kWorstCase  floor((stuffable - 1) / 4) stuff bits: 135 bits for 8 bytes.
// CAN-FD frames are timed as classic frames of their length at the nominal bitrate (an upper
// bound without bit-rate switch; the simulator answers classic frames only). Error frames
// take no time here: on the userspace bus they are reports, not wire traffic.
#pragma once

#include <cstdint>

#include "services/can/can_frame.hpp"

namespace egomi::can::dm {

enum class BitTiming { kExact, kNominal, kWorstCase };

// "exact", "nominal", "worst_case"; parse_bit_timing returns false on anything else.
const char* bit_timing_name(BitTiming timing);
bool parse_bit_timing(const char* name, BitTiming* timing);

// Bits the frame occupies on the wire, intermission included.
int frame_bits(const CanFrame& frame, BitTiming timing);

// frame_bits / bitrate, in ns (rounded up).
int64_t frame_time_ns(const CanFrame& frame, int64_t bitrate_bps, BitTiming timing);

// The bus as a timeline of back-to-back frames, first come first served (the simulator
// learns of a command only when it arrives, so frames it has already scheduled keep their
// slots; there is no arbitration by id between them). Not thread-safe.
class BusTimeline {
 public:
  explicit BusTimeline(int64_t bitrate_bps = 1'000'000, BitTiming timing = BitTiming::kExact);

  // A frame ready to go at ready_ns (CLOCK_MONOTONIC) starts when the bus is free and ends,
  // i.e. every node has received it, at the returned time; the bus is busy until then.
  int64_t occupy(const CanFrame& frame, int64_t ready_ns);

  int64_t free_at_ns() const { return free_at_ns_; }
  int64_t busy_ns() const { return busy_ns_; }  // total time frames occupied the bus
  int64_t bitrate_bps() const { return bitrate_bps_; }
  BitTiming timing() const { return timing_; }

 private:
  int64_t bitrate_bps_;
  BitTiming timing_;
  int64_t free_at_ns_ = 0;
  int64_t busy_ns_ = 0;
};

}  // namespace egomi::can::dm
