// read_parquet_file: reads back files of exactly the subset Writer produces (README.md):
// required FLOAT / INT64 leaves and required 3-level LIST<required FLOAT or INT64> columns,
// DATA_PAGE v1 pages with PLAIN values and RLE/bit-packed levels, UNCOMPRESSED or ZSTD, any
// number of row groups and pages. Anything else (another physical or logical type, optional fields,
// dictionary or v2 pages, another codec or encoding, encryption, lists of varying length) is
// rejected with a message naming the file, the column and the feature; so is every
// inconsistency a corrupt or truncated file shows. It never crashes on bad bytes and
// allocates no more than what page headers, checked against the file size, announce.
//
// Returns all columns in memory (used by tests and by tools that add a column to an
// existing file: read, then write a new file with the extra column).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "services/parquet/schema.hpp"

namespace egomi::parquet {

struct ColumnData {
  // list_size of a list column is found from the data; 0 when the file has no rows.
  ColumnSpec spec;
  std::vector<float> floats;  // kFloat32: one per row; kFloat32List: list_size per row
  std::vector<int64_t> ints;  // kInt64: one per row; kInt64List: list_size per row
};

struct ParquetFile {
  std::vector<ColumnData> columns;
  int64_t num_rows = 0;
  std::vector<std::pair<std::string, std::string>> key_value_metadata;
  std::string created_by;  // empty when absent
  int64_t row_groups = 0;
  int64_t data_pages = 0;  // over all columns and row groups
  // Codec of the column chunks (kNone for a file without row groups). A file whose chunks
  // mix codecs reads fine and reports the first chunk's.
  Compression compression = Compression::kNone;

  // Index of the column named `name`, or -1.
  int find(const std::string& name) const;
};

// Largest decompressed page this reader accepts.
inline constexpr int64_t kMaxPageBytes = int64_t{512} << 20;

// nullopt and *error ("parquet file '<path>': ...") when the file cannot be read or is
// outside the subset.
std::optional<ParquetFile> read_parquet_file(const std::string& path, std::string* error);

// The same for a file already in memory; `name` only labels error messages.
std::optional<ParquetFile> read_parquet_bytes(std::span<const uint8_t> bytes,
                                              const std::string& name, std::string* error);

}  // namespace egomi::parquet
