// UNCOMPRESSED / ZSTD page codecs (see compression.hpp).
#include "services/parquet/compression.hpp"

#include <zstd.h>

#include <string>

#include "services/parquet/parquet_error.hpp"

namespace egomi::parquet {

void compress_page(Compression compression, int zstd_level, std::span<const uint8_t> data,
                   std::vector<uint8_t>* out) {
  if (compression == Compression::kNone) {
    out->insert(out->end(), data.begin(), data.end());
    return;
  }
  const std::size_t start = out->size();
  out->resize(start + ZSTD_compressBound(data.size()));
  const std::size_t n =
      ZSTD_compress(out->data() + start, out->size() - start, data.data(), data.size(), zstd_level);
  if (ZSTD_isError(n)) {
    out->resize(start);
    throw ParquetError(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  }
  out->resize(start + n);
}

std::vector<uint8_t> decompress_page(Compression compression, std::span<const uint8_t> data,
                                     std::size_t uncompressed_size) {
  if (compression == Compression::kNone) {
    if (data.size() != uncompressed_size) {
      throw ParquetError("uncompressed page of " + std::to_string(data.size()) +
                         " bytes, header says " + std::to_string(uncompressed_size));
    }
    return {data.begin(), data.end()};
  }
  // A frame states its content size when known; it must agree with the page header before
  // anything is allocated for it.
  const unsigned long long frame_size = ZSTD_getFrameContentSize(data.data(), data.size());
  if (frame_size == ZSTD_CONTENTSIZE_ERROR) {
    throw ParquetError("zstd page is not a zstd frame");
  }
  if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size) {
    throw ParquetError("zstd frame holds " + std::to_string(frame_size) +
                       " bytes, page header says " + std::to_string(uncompressed_size));
  }
  std::vector<uint8_t> out(uncompressed_size);
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
  if (ZSTD_isError(n)) {
    throw ParquetError(std::string("zstd decompression failed: ") + ZSTD_getErrorName(n));
  }
  if (n != uncompressed_size) {
    throw ParquetError("zstd page decompressed to " + std::to_string(n) + " bytes, header says " +
                       std::to_string(uncompressed_size));
  }
  return out;
}

}  // namespace egomi::parquet
