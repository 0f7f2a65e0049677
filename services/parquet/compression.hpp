// Page compression: UNCOMPRESSED or ZSTD (libzstd, one zstd frame per page, as
// parquet-format Compression.md specifies). Decompression checks the size the page header
// announces and throws ParquetError on a corrupt or oversized frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "services/parquet/schema.hpp"

namespace egomi::parquet {

// Appends the compressed form of data to out. Throws ParquetError if libzstd fails.
void compress_page(Compression compression, int zstd_level, std::span<const uint8_t> data,
                   std::vector<uint8_t>* out);

// Returns exactly uncompressed_size bytes or throws ParquetError.
std::vector<uint8_t> decompress_page(Compression compression, std::span<const uint8_t> data,
                                     std::size_t uncompressed_size);

}  // namespace egomi::parquet
