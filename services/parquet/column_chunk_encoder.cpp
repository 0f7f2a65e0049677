// Column chunk encoding: pages, levels, compression, statistics (see column_chunk_encoder.hpp).
#include "services/parquet/column_chunk_encoder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "services/parquet/compression.hpp"
#include "services/parquet/format.hpp"
#include "services/parquet/rle_hybrid.hpp"

namespace egomi::parquet {
namespace {

static_assert(std::endian::native == std::endian::little,
              "PLAIN values are written straight from memory: little-endian hosts only");

template <typename T>
std::string plain_bytes(T value) {
  std::string out(sizeof(T), '\0');
  std::memcpy(out.data(), &value, sizeof(T));  // the platform is little-endian (x86-64, arm64)
  return out;
}

format::Statistics float_statistics(std::span<const float> values) {
  format::Statistics s;
  s.null_count = 0;
  int64_t nans = 0;
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
  for (float v : values) {
    if (std::isnan(v)) {
      ++nans;
      continue;
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  s.nan_count = nans;
  if (nans == 0 && !values.empty()) {
    if (lo == 0.0f) lo = -0.0f;
    if (hi == 0.0f) hi = 0.0f;
    s.min_value = plain_bytes(lo);
    s.max_value = plain_bytes(hi);
  }
  return s;
}

format::Statistics int64_statistics(std::span<const int64_t> values) {
  format::Statistics s;
  s.null_count = 0;
  if (!values.empty()) {
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    s.min_value = plain_bytes(*lo);
    s.max_value = plain_bytes(*hi);
  }
  return s;
}

template <typename T>
EncodedChunk encode_chunk(const ColumnSpec& spec, int64_t rows, std::span<const T> values,
                          const ChunkEncoding& enc, int32_t physical_type) {
  const bool list = is_list(spec.type);
  const int64_t per_row = list ? spec.list_size : 1;
  const int64_t rows_per_page = std::max<int64_t>(1, enc.page_values / per_row);

  EncodedChunk chunk;
  format::ColumnMetaData& m = chunk.metadata;
  m.type = physical_type;
  m.encodings = {format::kEncodingPlain, format::kEncodingRle};
  m.path_in_schema = list ? std::vector<std::string>{spec.name, "list", "element"}
                          : std::vector<std::string>{spec.name};
  m.codec = enc.compression == Compression::kZstd ? format::kCodecZstd : format::kCodecUncompressed;
  m.num_values = rows * per_row;
  m.data_page_offset = 0;

  std::vector<uint8_t> body;
  std::vector<uint8_t> levels;
  for (int64_t row = 0; row < rows; row += rows_per_page) {
    const int64_t page_rows = std::min(rows_per_page, rows - row);
    const int64_t count = page_rows * per_row;
    body.clear();
    if (list) {
      // Repetition: 0 starts a row, 1 continues its list. Definition: 1 = a present
      // element (max definition level 1: the repeated group; both other levels required).
      levels.assign(static_cast<std::size_t>(count), 1);
      for (int64_t r = 0; r < page_rows; ++r) levels[static_cast<std::size_t>(r * per_row)] = 0;
      encode_levels_with_length(levels, 1, &body);
      levels.assign(static_cast<std::size_t>(count), 1);
      encode_levels_with_length(levels, 1, &body);
    }
    const auto* first = reinterpret_cast<const uint8_t*>(values.data() + row * per_row);
    body.insert(body.end(), first, first + count * static_cast<int64_t>(sizeof(T)));

    std::vector<uint8_t> compressed;
    compress_page(enc.compression, enc.zstd_level, body, &compressed);

    format::PageHeader header;
    header.type = format::kPageData;
    header.uncompressed_page_size = static_cast<int32_t>(body.size());
    header.compressed_page_size = static_cast<int32_t>(compressed.size());
    header.data_page_header =
        format::DataPageHeader{static_cast<int32_t>(count), format::kEncodingPlain,
                               format::kEncodingRle, format::kEncodingRle};
    const std::size_t header_at = chunk.bytes.size();
    format::encode_page_header(header, &chunk.bytes);
    const auto header_size = static_cast<int64_t>(chunk.bytes.size() - header_at);
    chunk.bytes.insert(chunk.bytes.end(), compressed.begin(), compressed.end());
    m.total_uncompressed_size += header_size + static_cast<int64_t>(body.size());
    m.total_compressed_size += header_size + static_cast<int64_t>(compressed.size());
  }
  return chunk;
}

}  // namespace

EncodedChunk encode_float_chunk(const ColumnSpec& spec, int64_t rows, std::span<const float> values,
                                const ChunkEncoding& encoding) {
  EncodedChunk chunk = encode_chunk(spec, rows, values, encoding, format::kTypeFloat);
  chunk.metadata.statistics = float_statistics(values);
  return chunk;
}

EncodedChunk encode_int64_chunk(const ColumnSpec& spec, int64_t rows,
                                std::span<const int64_t> values, const ChunkEncoding& encoding) {
  EncodedChunk chunk = encode_chunk(spec, rows, values, encoding, format::kTypeInt64);
  chunk.metadata.statistics = int64_statistics(values);
  return chunk;
}

}  // namespace egomi::parquet
