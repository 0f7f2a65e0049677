// Golden bytes of the RLE / bit-packed hybrid level encoding (Encodings.md) and round trips.
#include "services/parquet/rle_hybrid.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "services/parquet/parquet_error.hpp"

namespace egomi::parquet {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes encode(const Bytes& levels, int bit_width) {
  Bytes out;
  encode_levels(levels, bit_width, &out);
  return out;
}

TEST(RleHybrid, BitWidthOfMaxLevel) {
  EXPECT_EQ(level_bit_width(0), 0);
  EXPECT_EQ(level_bit_width(1), 1);
  EXPECT_EQ(level_bit_width(2), 2);
  EXPECT_EQ(level_bit_width(3), 2);
  EXPECT_EQ(level_bit_width(4), 3);
}

TEST(RleHybrid, LongRunIsOneRleRun) {
  // header = count << 1 = 20, then the value in one byte.
  EXPECT_EQ(encode(Bytes(10, 1), 1), (Bytes{0x14, 0x01}));
  // 300 values: header 600 as a varint.
  EXPECT_EQ(encode(Bytes(300, 1), 1), (Bytes{0xD8, 0x04, 0x01}));
}

TEST(RleHybrid, ShortRunsAreBitPackedLsbFirst) {
  // One group: header (1 << 1) | 1 = 3; bits LSB first.
  EXPECT_EQ(encode({1, 0, 1, 0, 1, 0, 1, 0}, 1), (Bytes{0x03, 0x55}));
  // The example of Encodings.md: 0..7 with bit width 3.
  EXPECT_EQ(encode({0, 1, 2, 3, 4, 5, 6, 7}, 3), (Bytes{0x03, 0x88, 0xC6, 0xFA}));
  // A partial last group is padded with zeros.
  EXPECT_EQ(encode({0, 1, 1}, 1), (Bytes{0x03, 0x06}));
  // Repetition levels of two rows of a 3-element list.
  EXPECT_EQ(encode({0, 1, 1, 0, 1, 1}, 1), (Bytes{0x03, 0x36}));
}

TEST(RleHybrid, MixesBitPackedGroupsAndRuns) {
  // A 29-element list row: [0, 1 x 28]. The first group of 8 is bit-packed (0xFE), the
  // remaining 21 ones form an RLE run (header 42).
  Bytes row(29, 1);
  row[0] = 0;
  EXPECT_EQ(encode(row, 1), (Bytes{0x03, 0xFE, 0x2A, 0x01}));
}

TEST(RleHybrid, LengthPrefixIsFourBytesLittleEndian) {
  Bytes out;
  encode_levels_with_length(Bytes(10, 1), 1, &out);
  EXPECT_EQ(out, (Bytes{0x02, 0x00, 0x00, 0x00, 0x14, 0x01}));
}

TEST(RleHybrid, RandomRoundTrips) {
  const unsigned seed = 20261213;
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 500; ++trial) {
    const int width = 1 + static_cast<int>(rng() % 3);
    const int max_level = (1 << width) - 1;
    const std::size_t n = rng() % 2000;
    Bytes levels(n);
    uint8_t value = 0;
    for (auto& l : levels) {
      if (rng() % 4 == 0) value = static_cast<uint8_t>(rng() % (max_level + 1));  // runs and noise
      l = value;
    }
    const Bytes bytes = encode(levels, width);
    EXPECT_EQ(decode_levels(bytes, width, n, max_level), levels)
        << "seed " << seed << " trial " << trial;
  }
}

TEST(RleHybrid, DecoderRejectsBadData) {
  EXPECT_THROW(decode_levels(Bytes{0x14}, 1, 10, 1), ParquetError);        // value byte missing
  EXPECT_THROW(decode_levels(Bytes{0x14, 0x01}, 1, 11, 1), ParquetError);  // too few levels
  EXPECT_THROW(decode_levels(Bytes{0x14, 0x02}, 2, 10, 1), ParquetError);  // level 2 > max 1
  EXPECT_THROW(decode_levels(Bytes{0x00, 0x01}, 1, 1, 1), ParquetError);   // empty run
  EXPECT_THROW(decode_levels(Bytes(12, 0xFF), 1, 1, 1), ParquetError);     // endless varint
  EXPECT_THROW(decode_levels(Bytes{0x03}, 1, 8, 1), ParquetError);         // packed bytes missing
}

}  // namespace
}  // namespace egomi::parquet
