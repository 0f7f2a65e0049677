// Helpers of the parquet tests: a temporary folder, whole-file I/O, a LeRobot-like sample
// table (deterministic values, including NaN, ±inf and -0.0 when asked), a table with an
// int64 list column (int64 extremes among its values) and a footer
// rewriter to build files just outside the supported subset.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "services/parquet/file_metadata.hpp"
#include "services/parquet/reader.hpp"
#include "services/parquet/writer.hpp"

#include "tests/support/temp_dir.hpp"

namespace egomi::parquet::test_files {

// mkdtemp folder under $TMPDIR (or /tmp), removed with its contents on destruction.
using egomi::testing::TempDir;

std::vector<uint8_t> read_bytes(const std::string& path);
void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes);

// Column values kept the way the reader returns them.
struct Table {
  std::vector<ColumnSpec> schema;
  std::vector<ColumnData> columns;  // spec, floats or ints
  int64_t rows = 0;
};

// observation.state (list of list_size), action (list of list_size), timestamp (float),
// frame_index, episode_index, index, task_index (int64): the LeRobot v2.1 data columns.
// specials: put NaN, ±inf, -0.0, denormals and extremes among the values.
Table lerobot_table(int64_t rows, int list_size, bool specials, uint32_t seed);

// sparks.keyframes (int64 list of list_size), observation.state (float list of 3),
// timestamp (float), index (int64). The int64 list holds the extremes (INT64_MIN,
// INT64_MAX, 0, -1, ±(2^53 + 1), which no double holds) among random 64-bit values.
Table int64_list_table(int64_t rows, int list_size, uint32_t seed);

// Writes table through append_row (row_api) or append_columns; ADD_FAILURE on errors.
bool write_table(const std::string& path, const Table& table, const WriterOptions& options,
                 bool row_api = true);

// True when the two float vectors are bitwise identical; names the first difference.
::testing::AssertionResult same_bits(const std::vector<float>& a, const std::vector<float>& b);

// Compares a file read back with the table written (schema, list sizes, every value's bits).
::testing::AssertionResult same_table(const ParquetFile& file, const Table& table);

// Decodes the footer of a whole file, lets edit() change it, and re-encodes the file.
std::vector<uint8_t> rewrite_footer(const std::vector<uint8_t>& file,
                                    const std::function<void(format::FileMetaData&)>& edit);
format::FileMetaData footer_of(const std::vector<uint8_t>& file);

}  // namespace egomi::parquet::test_files
