// The RLE / bit-packed hybrid encoding of Parquet repetition and definition levels
// (parquet-format Encodings.md, "Run Length Encoding / Bit-Packing Hybrid (RLE = 3)").
//
//   encoded-data  := run*
//   rle-run       := ULEB128(count << 1)            value in ceil(bit_width / 8) bytes, LE
//   bitpacked-run := ULEB128(groups << 1 | 1)       groups * 8 values, bit_width bits each,
//                                                   packed LSB first
// Data page v1 puts a 4-byte little-endian length before the runs (add_length_prefix).
// bit_width is the number of bits of the column's max level (1 for max level 1).
//
// The encoder writes runs of 8 or more equal values as RLE and the rest bit-packed in
// groups of 8 (at most 63 groups per run, as parquet-mr and Arrow do; only the final group
// of the page is padded with zeros). The decoder accepts any valid run sequence and throws
// ParquetError when the data ends early or a value exceeds max_level.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace egomi::parquet {

// Bits needed for values 0..max_level (0 for max_level 0).
int level_bit_width(int max_level);

// Appends the hybrid encoding of levels (each < 2^bit_width) to out, without length prefix.
void encode_levels(std::span<const uint8_t> levels, int bit_width, std::vector<uint8_t>* out);

// Appends the 4-byte little-endian length, then the encoding (data page v1 layout).
void encode_levels_with_length(std::span<const uint8_t> levels, int bit_width,
                               std::vector<uint8_t>* out);

// Decodes exactly `count` levels from bytes (no length prefix). Throws ParquetError.
std::vector<uint8_t> decode_levels(std::span<const uint8_t> bytes, int bit_width, std::size_t count,
                                   int max_level);

}  // namespace egomi::parquet
