// Implementation of the CAN bit-time model and the bus timeline (bus_timing.hpp).
#include "services/dm/bus_timing.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace egomi::can::dm {

namespace {

constexpr int kTrailerBits = 13;  // CRC delimiter, ACK slot and delimiter, EOF, intermission

// The frame's bits from SOF to the end of the CRC, MSB first, without stuffing.
struct BitStream {
  std::array<uint8_t, 64 + 8 * kFdMaxLen> bits{};
  int size = 0;
  void push(uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) bits[static_cast<std::size_t>(size++)] = (value >> i) & 1u;
  }
};

// CRC-15/CAN (polynomial 0x4599) over the bits so far.
uint32_t crc15(const BitStream& s) {
  uint32_t crc = 0;
  for (int i = 0; i < s.size; ++i) {
    const uint32_t next = s.bits[static_cast<std::size_t>(i)] ^ ((crc >> 14) & 1u);
    crc = (crc << 1) & 0x7FFFu;
    if (next != 0) crc ^= 0x4599u;
  }
  return crc;
}

BitStream stuffable_bits(const CanFrame& f) {
  BitStream s;
  const std::size_t n = f.remote ? 0 : std::min<std::size_t>(f.len, kFdMaxLen);
  s.push(0, 1);  // SOF
  if (f.extended) {
    s.push((f.id >> 18) & 0x7FF, 11);
    s.push(1, 1);  // SRR
    s.push(1, 1);  // IDE
    s.push(f.id & 0x3FFFF, 18);
  } else {
    s.push(f.id & 0x7FF, 11);
  }
  s.push(f.remote ? 1 : 0, 1);  // RTR
  if (f.extended) {
    s.push(0, 2);  // r1, r0
  } else {
    s.push(0, 2);  // IDE, r0
  }
  s.push(std::min<uint32_t>(f.len, 15), 4);
  for (std::size_t i = 0; i < n; ++i) s.push(f.data[i], 8);
  s.push(crc15(s), 15);
  return s;
}

int stuff_bits(const BitStream& s) {
  int stuffed = 0;
  int run = 0;
  uint8_t last = 2;
  for (int i = 0; i < s.size; ++i) {
    const uint8_t b = s.bits[static_cast<std::size_t>(i)];
    run = (b == last) ? run + 1 : 1;
    last = b;
    if (run == 5) {
      ++stuffed;
      last = static_cast<uint8_t>(1 - b);  // the stuff bit starts the next run
      run = 1;
    }
  }
  return stuffed;
}

}  // namespace

const char* bit_timing_name(BitTiming timing) {
  switch (timing) {
    case BitTiming::kExact: return "exact";
    case BitTiming::kNominal: return "nominal";
    case BitTiming::kWorstCase: return "worst_case";
  }
  return "exact";
}

bool parse_bit_timing(const char* name, BitTiming* timing) {
  for (BitTiming t : {BitTiming::kExact, BitTiming::kNominal, BitTiming::kWorstCase}) {
    if (std::strcmp(name, bit_timing_name(t)) == 0) {
      *timing = t;
      return true;
    }
  }
  return false;
}

int frame_bits(const CanFrame& frame, BitTiming timing) {
  if (frame.error) return 0;
  const int n = frame.remote ? 0 : static_cast<int>(std::min<std::size_t>(frame.len, kFdMaxLen));
  const int stuffable = (frame.extended ? 54 : 34) + 8 * n;
  switch (timing) {
    case BitTiming::kNominal: return stuffable + kTrailerBits;
    case BitTiming::kWorstCase: return stuffable + (stuffable - 1) / 4 + kTrailerBits;
    case BitTiming::kExact: break;
  }
  const BitStream s = stuffable_bits(frame);
  return s.size + stuff_bits(s) + kTrailerBits;
}

int64_t frame_time_ns(const CanFrame& frame, int64_t bitrate_bps, BitTiming timing) {
  if (bitrate_bps <= 0) return 0;
  const int64_t bits = frame_bits(frame, timing);
  return (bits * 1'000'000'000 + bitrate_bps - 1) / bitrate_bps;
}

BusTimeline::BusTimeline(int64_t bitrate_bps, BitTiming timing) : bitrate_bps_(bitrate_bps), timing_(timing) {}

int64_t BusTimeline::occupy(const CanFrame& frame, int64_t ready_ns) {
  const int64_t duration = frame_time_ns(frame, bitrate_bps_, timing_);
  const int64_t start = std::max(ready_ns, free_at_ns_);
  free_at_ns_ = start + duration;
  busy_ns_ += duration;
  return free_at_ns_;
}

}  // namespace egomi::can::dm
