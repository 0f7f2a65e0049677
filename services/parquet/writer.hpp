// Writer: streams rows into one Parquet file of the egomi::parquet subset (README.md).
//
// The caller appends rows (append_row) or column batches (append_columns); values are
// buffered per column until row_group_rows rows are held, then that row group is encoded,
// compressed and written. close() writes the last (partial) row group and the footer.
// Memory: about row_group_rows x (bytes of one row) for the buffers, plus one encoded column
// chunk at a time.
//
// Errors are returned, never thrown: open() returns nullptr and fills *error; the other
// calls return false and error() says why.
//   - Bad input (wrong cell count, wrong cell type, wrong list length) rejects that call
//     only: nothing of it is appended and the writer stays usable.
//   - An I/O failure (errno text and path in the message) fails the writer for good:
//     later calls return false. The file is then incomplete.
// The writer writes straight to `path` (created or truncated, mode 0644): atomic
// replacement (write to a temporary name, rename) is the caller's business. A Writer
// destroyed without close() closes its descriptor and leaves a file without a footer,
// which every Parquet reader rejects.
//
// Threading: not synchronised; use from one thread at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "services/parquet/file_metadata.hpp"
#include "services/parquet/schema.hpp"

namespace egomi::parquet {

struct WriterOptions {
  Compression compression = Compression::kZstd;
  int zstd_level = 3;                // libzstd level, 1..19 (negative: fast modes)
  int64_t row_group_rows = 100000;   // rows per row group, >= 1
  int64_t page_values = 256 * 1024;  // leaf values per data page, 1 .. kMaxPageValues;
                                     // list pages hold whole rows (at least one)
  // File key/value metadata, written in order (e.g. {"huggingface", "{...json...}"}).
  std::vector<std::pair<std::string, std::string>> key_value_metadata;
  bool fsync_on_close = false;  // fsync(2) the file before close() returns
};

inline constexpr int64_t kMaxPageValues = int64_t{1} << 24;

// One cell of a row: a float32 scalar, an int64 scalar, or the list_size values of a
// float32 list (kFloat32List) or an int64 list (kInt64List).
using Cell = std::variant<float, int64_t, std::span<const float>, std::span<const int64_t>>;

// Values of one column for a batch of n rows: n floats (kFloat32), n int64 (kInt64),
// n * list_size floats (kFloat32List) or n * list_size int64 (kInt64List), row after row.
using ColumnValues = std::variant<std::span<const float>, std::span<const int64_t>>;

// "egomi parquet writer version <project version>", the file's created_by.
std::string created_by();

class Writer {
 public:
  // Checks schema and options, then creates path. nullptr (and *error) on bad schema or
  // options ("column 2 'action': list_size must be >= 1") or when open(2) fails.
  static std::unique_ptr<Writer> open(const std::string& path, std::vector<ColumnSpec> schema,
                                      WriterOptions options, std::string* error);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // row[i] is the cell of schema()[i].
  bool append_row(std::span<const Cell> row);
  // columns[i] holds `rows` rows of schema()[i].
  bool append_columns(int64_t rows, std::span<const ColumnValues> columns);
  // Writes what is buffered and the footer, then closes the file. False on I/O failure or
  // when the writer had failed before. Later calls fail with "writer is closed".
  bool close();

  const std::string& error() const { return error_; }
  bool failed() const { return failed_; }
  int64_t rows() const { return rows_total_; }
  const std::vector<ColumnSpec>& schema() const { return schema_; }
  const std::string& path() const { return path_; }

 private:
  struct ColumnBuffer {
    std::vector<float> floats;
    std::vector<int64_t> ints;
  };
  Writer(std::string path, int fd, std::vector<ColumnSpec> schema, WriterOptions options);
  bool usable();
  bool reject(std::string message);
  bool fail(std::string message);
  bool write_bytes(std::span<const uint8_t> bytes);
  bool flush_row_group();
  bool write_footer();

  std::string path_;
  int fd_ = -1;
  std::vector<ColumnSpec> schema_;
  WriterOptions options_;
  std::vector<ColumnBuffer> buffers_;
  int64_t rows_buffered_ = 0;
  int64_t rows_total_ = 0;
  int64_t offset_ = 0;
  std::vector<format::RowGroup> groups_;
  std::string error_;
  bool failed_ = false;
  bool closed_ = false;
};

}  // namespace egomi::parquet
