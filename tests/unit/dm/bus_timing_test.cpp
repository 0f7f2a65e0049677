// Bit-time model of classic CAN frames and the bus timeline (services/dm/bus_timing.hpp).
// Exact counts come from a bit-level reference (SOF..CRC stream, CRC-15/CAN polynomial 0x4599
// whose check value over "123456789" is 0x059E, five-equal-bits stuffing, 13 trailer bits).
#include "services/dm/bus_timing.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "tests/unit/dm/dm_test_frames.hpp"

namespace egomi::can::dm {
namespace {

using namespace egomi::can::dm::test;

CanFrame frame(uint32_t id, std::vector<uint8_t> data) { return frame_of(id, data); }

TEST(DmBusTiming, NominalAndWorstCaseBitCounts) {
  const CanFrame eight_bytes = frame(0x011, std::vector<uint8_t>(8, 0xAB));
  // 47 + 8n: 111 bits; stuffable 34 + 64 = 98 -> floor(97 / 4) = 24 stuff bits: 135.
  EXPECT_EQ(frame_bits(eight_bytes, BitTiming::kNominal), 111);
  EXPECT_EQ(frame_bits(eight_bytes, BitTiming::kWorstCase), 135);
  const CanFrame empty = frame(0x011, {});
  EXPECT_EQ(frame_bits(empty, BitTiming::kNominal), 47);
  EXPECT_EQ(frame_bits(empty, BitTiming::kWorstCase), 47 + 8);  // floor(33 / 4)
  CanFrame extended = eight_bytes;
  extended.extended = true;
  EXPECT_EQ(frame_bits(extended, BitTiming::kNominal), 131);     // 67 + 64
  EXPECT_EQ(frame_bits(extended, BitTiming::kWorstCase), 160);   // + floor(117 / 4) = 29
  CanFrame error = eight_bytes;
  error.error = true;
  EXPECT_EQ(frame_bits(error, BitTiming::kExact), 0);
}

TEST(DmBusTiming, ExactBitCountsOfRealFrames) {
  // Values from the bit-level reference described at the top of this file.
  EXPECT_EQ(frame_bits(frame(0x001, std::vector<uint8_t>(8, 0x00)), BitTiming::kExact), 128);  // 17 stuff bits
  EXPECT_EQ(frame_bits(frame(0x011, {0x7F, 0xFF, 0x7F, 0xF0, 0x51, 0x33, 0x37, 0xFF}), BitTiming::kExact), 120);
  EXPECT_EQ(frame_bits(frame(0x001, {0x7F, 0xFF, 0x7F, 0xF0, 0x51, 0x33, 0x37, 0xFF}), BitTiming::kExact), 121);
  EXPECT_EQ(frame_bits(frame(0x7FF, std::vector<uint8_t>(8, 0xFF)), BitTiming::kExact), 126);
  EXPECT_EQ(frame_bits(frame(0x555, std::vector<uint8_t>(8, 0x55)), BitTiming::kExact), 112);  // 1 stuff bit
  EXPECT_EQ(frame_bits(frame(0x001, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}), BitTiming::kExact), 125);
}

TEST(DmBusTiming, ExactLiesBetweenNominalAndWorstCase) {
  for (uint32_t id = 0; id < 0x800; id += 37) {
    std::vector<uint8_t> data;
    for (std::size_t n = 0; n <= 8; ++n) {
      const CanFrame f = frame(id, data);
      const int exact = frame_bits(f, BitTiming::kExact);
      EXPECT_GE(exact, frame_bits(f, BitTiming::kNominal));
      EXPECT_LE(exact, frame_bits(f, BitTiming::kWorstCase));
      data.push_back(static_cast<uint8_t>(id * 7 + n * 13));
    }
  }
}

TEST(DmBusTiming, FrameTimeAtOneMegabit) {
  const CanFrame f = frame(0x011, std::vector<uint8_t>(8, 0xAB));
  EXPECT_EQ(frame_time_ns(f, 1'000'000, BitTiming::kNominal), 111'000);
  EXPECT_EQ(frame_time_ns(f, 1'000'000, BitTiming::kWorstCase), 135'000);
  EXPECT_EQ(frame_time_ns(f, 500'000, BitTiming::kNominal), 222'000);
  const int64_t exact = frame_time_ns(f, 1'000'000, BitTiming::kExact);
  EXPECT_GE(exact, 111'000);
  EXPECT_LE(exact, 135'000);
}

TEST(DmBusTiming, TimelineSerialisesFrames) {
  BusTimeline bus(1'000'000, BitTiming::kNominal);
  const CanFrame f = frame(0x001, std::vector<uint8_t>(8, 0));
  // Three frames ready at once go back to back.
  EXPECT_EQ(bus.occupy(f, 1'000'000), 1'111'000);
  EXPECT_EQ(bus.occupy(f, 1'000'000), 1'222'000);
  EXPECT_EQ(bus.occupy(f, 1'000'000), 1'333'000);
  // One ready after the bus went idle starts at once.
  EXPECT_EQ(bus.occupy(f, 2'000'000), 2'111'000);
  EXPECT_EQ(bus.busy_ns(), 4 * 111'000);
  EXPECT_EQ(bus.free_at_ns(), 2'111'000);
}

TEST(DmBusTiming, Names) {
  BitTiming t = BitTiming::kExact;
  EXPECT_TRUE(parse_bit_timing("worst_case", &t));
  EXPECT_EQ(t, BitTiming::kWorstCase);
  EXPECT_TRUE(parse_bit_timing("nominal", &t));
  EXPECT_EQ(t, BitTiming::kNominal);
  EXPECT_FALSE(parse_bit_timing("fast", &t));
  EXPECT_STREQ(bit_timing_name(BitTiming::kExact), "exact");
}

}  // namespace
}  // namespace egomi::can::dm
