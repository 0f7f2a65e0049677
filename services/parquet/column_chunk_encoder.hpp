// Encodes one column chunk of a row group: data pages (DataPageHeader v1, PLAIN values,
// RLE/bit-packed hybrid levels with 4-byte length prefix for list columns), each
// compressed on its own, and the chunk's ColumnMetaData with statistics.
//
// Pages hold at most page_values leaf values; list columns split pages at row boundaries
// (at least one row per page), so every page starts with repetition level 0.
//
// Statistics: null_count 0 always. float32: nan_count always; min_value/max_value from the
// non-NaN values with min zero written as -0.0 and max zero as +0.0 (parquet.thrift's
// ColumnOrder rules), and left out when the chunk has any NaN (or no values), so that no
// reader that predates the NaN rules can skip data on their account. int64 (scalar or
// list): min and max over every value of the chunk.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "services/parquet/file_metadata.hpp"
#include "services/parquet/schema.hpp"

namespace egomi::parquet {

struct ChunkEncoding {
  Compression compression = Compression::kZstd;
  int zstd_level = 3;
  int64_t page_values = 0;
};

struct EncodedChunk {
  std::vector<uint8_t> bytes;       // page headers and pages, as they go into the file
  format::ColumnMetaData metadata;  // data_page_offset relative to the chunk start (0)
};

// rows rows of spec; values hold rows (scalars) or rows * list_size (lists) values.
// encode_float_chunk takes kFloat32 / kFloat32List, encode_int64_chunk kInt64 / kInt64List.
// Throws ParquetError if compression fails.
EncodedChunk encode_float_chunk(const ColumnSpec& spec, int64_t rows, std::span<const float> values,
                                const ChunkEncoding& encoding);
EncodedChunk encode_int64_chunk(const ColumnSpec& spec, int64_t rows,
                                std::span<const int64_t> values, const ChunkEncoding& encoding);

}  // namespace egomi::parquet
