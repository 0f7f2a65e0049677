// RLE / bit-packed hybrid encoder and decoder for levels (see rle_hybrid.hpp).
#include "services/parquet/rle_hybrid.hpp"

#include <algorithm>
#include <string>

#include "services/parquet/parquet_error.hpp"

namespace egomi::parquet {
namespace {

constexpr std::size_t kMinRleRun = 8;
constexpr std::size_t kMaxGroupsPerRun = 63;

void put_varint(uint64_t value, std::vector<uint8_t>* out) {
  while (value >= 0x80) {
    out->push_back(static_cast<uint8_t>(value | 0x80));
    value >>= 7;
  }
  out->push_back(static_cast<uint8_t>(value));
}

std::size_t run_length(std::span<const uint8_t> levels, std::size_t start) {
  std::size_t end = start + 1;
  while (end < levels.size() && levels[end] == levels[start]) {
    ++end;
  }
  return end - start;
}

void put_rle_run(uint8_t value, std::size_t count, int bit_width, std::vector<uint8_t>* out) {
  put_varint(static_cast<uint64_t>(count) << 1, out);
  const int value_bytes = (bit_width + 7) / 8;
  for (int i = 0; i < value_bytes; ++i) {
    out->push_back(i == 0 ? value : 0);  // levels fit in 8 bits
  }
}

// Bit-packs levels[start, start + 8 * groups), padding past the end with zeros.
void put_bitpacked_run(std::span<const uint8_t> levels, std::size_t start, std::size_t groups,
                       int bit_width, std::vector<uint8_t>* out) {
  put_varint((static_cast<uint64_t>(groups) << 1) | 1, out);
  uint32_t acc = 0;
  int acc_bits = 0;
  for (std::size_t i = 0; i < groups * 8; ++i) {
    const std::size_t index = start + i;
    const uint32_t value = index < levels.size() ? levels[index] : 0;
    acc |= value << acc_bits;
    acc_bits += bit_width;
    while (acc_bits >= 8) {
      out->push_back(static_cast<uint8_t>(acc));
      acc >>= 8;
      acc_bits -= 8;
    }
  }
  // groups * 8 * bit_width is a multiple of 8: nothing is left in acc.
}

}  // namespace

int level_bit_width(int max_level) {
  int bits = 0;
  while (max_level > 0) {
    ++bits;
    max_level >>= 1;
  }
  return bits;
}

void encode_levels(std::span<const uint8_t> levels, int bit_width, std::vector<uint8_t>* out) {
  std::size_t i = 0;
  while (i < levels.size()) {
    const std::size_t run = run_length(levels, i);
    if (run >= kMinRleRun) {
      put_rle_run(levels[i], run, bit_width, out);
      i += run;
      continue;
    }
    // Bit-pack groups of 8 until a long run starts at a group boundary (or the data ends).
    const std::size_t start = i;
    std::size_t groups = 0;
    while (i < levels.size() && groups < kMaxGroupsPerRun) {
      if (groups > 0 && run_length(levels, i) >= kMinRleRun) {
        break;
      }
      ++groups;
      i = std::min(levels.size(), i + 8);
    }
    put_bitpacked_run(levels, start, groups, bit_width, out);
  }
}

void encode_levels_with_length(std::span<const uint8_t> levels, int bit_width,
                               std::vector<uint8_t>* out) {
  const std::size_t length_at = out->size();
  out->resize(length_at + 4);
  encode_levels(levels, bit_width, out);
  const auto length = static_cast<uint32_t>(out->size() - length_at - 4);
  for (int b = 0; b < 4; ++b) {
    (*out)[length_at + b] = static_cast<uint8_t>(length >> (8 * b));
  }
}

std::vector<uint8_t> decode_levels(std::span<const uint8_t> bytes, int bit_width, std::size_t count,
                                   int max_level) {
  if (bit_width < 1 || bit_width > 8) {
    throw ParquetError("levels: unsupported bit width " + std::to_string(bit_width));
  }
  std::vector<uint8_t> levels;
  levels.reserve(std::min<std::size_t>(count, bytes.size() * 8 * 64));
  std::size_t pos = 0;
  auto next_byte = [&]() -> uint8_t {
    if (pos >= bytes.size()) {
      throw ParquetError("levels: data ends after " + std::to_string(levels.size()) + " of " +
                         std::to_string(count) + " levels");
    }
    return bytes[pos++];
  };
  auto check = [&](uint32_t value) {
    if (value > static_cast<uint32_t>(max_level)) {
      throw ParquetError("levels: level " + std::to_string(value) + " exceeds the maximum " +
                         std::to_string(max_level));
    }
  };
  while (levels.size() < count) {
    uint64_t header = 0;
    for (int shift = 0;; shift += 7) {
      if (shift >= 64) {
        throw ParquetError("levels: run header varint too long");
      }
      const uint8_t byte = next_byte();
      header |= static_cast<uint64_t>(byte & 0x7F) << shift;
      if ((byte & 0x80) == 0) {
        break;
      }
    }
    if ((header & 1) == 0) {
      const uint64_t run = header >> 1;
      if (run == 0) {
        throw ParquetError("levels: empty RLE run");
      }
      uint32_t value = 0;
      for (int b = 0; b < (bit_width + 7) / 8; ++b) {
        value |= static_cast<uint32_t>(next_byte()) << (8 * b);
      }
      check(value);
      const std::size_t take =
          static_cast<std::size_t>(std::min<uint64_t>(run, count - levels.size()));
      levels.insert(levels.end(), take, static_cast<uint8_t>(value));
    } else {
      const uint64_t groups = header >> 1;
      if (groups == 0) {
        throw ParquetError("levels: empty bit-packed run");
      }
      if (groups > bytes.size()) {  // each group takes bit_width >= 1 bytes
        throw ParquetError("levels: bit-packed run runs past the end");
      }
      const uint64_t values = groups * 8;
      uint32_t acc = 0;
      int acc_bits = 0;
      const uint32_t mask = (1u << bit_width) - 1;
      // Stops at `count`: the zero padding of the final group need not be read.
      for (uint64_t v = 0; v < values && levels.size() < count; ++v) {
        while (acc_bits < bit_width) {
          acc |= static_cast<uint32_t>(next_byte()) << acc_bits;
          acc_bits += 8;
        }
        const uint32_t value = acc & mask;
        acc >>= bit_width;
        acc_bits -= bit_width;
        check(value);
        levels.push_back(static_cast<uint8_t>(value));
      }
    }
  }
  return levels;
}

}  // namespace egomi::parquet
