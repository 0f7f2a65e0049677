// Writer: schema checks, row buffering, row group flushes and the footer (see writer.hpp).
#include "services/parquet/writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>

#include "services/parquet/column_chunk_encoder.hpp"
#include "services/parquet/format.hpp"
#include "services/parquet/parquet_error.hpp"

#ifndef EGOMI_PARQUET_VERSION
#define EGOMI_PARQUET_VERSION "0"
#endif

namespace egomi::parquet {
namespace {

std::string column_label(std::size_t index, const ColumnSpec& spec) {
  return "column " + std::to_string(index) + " '" + spec.name + "'";
}

std::string check_schema(const std::vector<ColumnSpec>& schema, const WriterOptions& options) {
  if (schema.empty()) return "the schema has no columns";
  std::set<std::string> names;
  for (std::size_t i = 0; i < schema.size(); ++i) {
    const ColumnSpec& c = schema[i];
    if (c.name.empty()) return "column " + std::to_string(i) + " has an empty name";
    if (!names.insert(c.name).second) return column_label(i, c) + ": the name is used twice";
    if (is_list(c.type)) {
      if (c.list_size < 1 || c.list_size > kMaxPageValues) {
        return column_label(i, c) + ": list_size must be in 1.." + std::to_string(kMaxPageValues) +
               ", got " + std::to_string(c.list_size);
      }
    } else if (c.list_size != 0) {
      return column_label(i, c) + ": list_size must be 0 for a scalar column, got " +
             std::to_string(c.list_size);
    }
  }
  if (options.row_group_rows < 1) {
    return "row_group_rows must be >= 1, got " + std::to_string(options.row_group_rows);
  }
  if (options.page_values < 1 || options.page_values > kMaxPageValues) {
    return "page_values must be in 1.." + std::to_string(kMaxPageValues) + ", got " +
           std::to_string(options.page_values);
  }
  if (options.compression == Compression::kZstd &&
      (options.zstd_level < ZSTD_minCLevel() || options.zstd_level > ZSTD_maxCLevel() ||
       options.zstd_level == 0)) {
    return "zstd_level must be in " + std::to_string(ZSTD_minCLevel()) + ".." +
           std::to_string(ZSTD_maxCLevel()) + " and not 0, got " +
           std::to_string(options.zstd_level);
  }
  return {};
}

std::vector<format::SchemaElement> schema_elements(const std::vector<ColumnSpec>& schema) {
  std::vector<format::SchemaElement> out;
  format::SchemaElement root;
  root.name = "schema";
  root.num_children = static_cast<int32_t>(schema.size());
  out.push_back(root);
  for (const ColumnSpec& c : schema) {
    if (is_list(c.type)) {
      format::SchemaElement outer;
      outer.name = c.name;
      outer.repetition_type = format::kRequired;
      outer.num_children = 1;
      outer.converted_type = format::kConvertedList;
      outer.logical_type = format::kLogicalList;
      format::SchemaElement list;
      list.name = "list";
      list.repetition_type = format::kRepeated;
      list.num_children = 1;
      format::SchemaElement element;
      element.name = "element";
      element.type = is_int64(c.type) ? format::kTypeInt64 : format::kTypeFloat;
      element.repetition_type = format::kRequired;
      out.push_back(outer);
      out.push_back(list);
      out.push_back(element);
    } else {
      format::SchemaElement leaf;
      leaf.name = c.name;
      leaf.type = c.type == ColumnType::kInt64 ? format::kTypeInt64 : format::kTypeFloat;
      leaf.repetition_type = format::kRequired;
      out.push_back(leaf);
    }
  }
  return out;
}

}  // namespace

std::string created_by() {
  return std::string("egomi parquet writer version ") + EGOMI_PARQUET_VERSION;
}

std::unique_ptr<Writer> Writer::open(const std::string& path, std::vector<ColumnSpec> schema,
                                     WriterOptions options, std::string* error) {
  std::string problem = check_schema(schema, options);
  if (!problem.empty()) {
    if (error) *error = "parquet writer for '" + path + "': " + problem;
    return nullptr;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (error) *error = "open '" + path + "': " + std::strerror(errno);
    return nullptr;
  }
  std::unique_ptr<Writer> w(new Writer(path, fd, std::move(schema), std::move(options)));
  if (!w->write_bytes({reinterpret_cast<const uint8_t*>(format::kMagic.data()), 4})) {
    if (error) *error = w->error();
    return nullptr;
  }
  return w;
}

Writer::Writer(std::string path, int fd, std::vector<ColumnSpec> schema, WriterOptions options)
    : path_(std::move(path)),
      fd_(fd),
      schema_(std::move(schema)),
      options_(std::move(options)),
      buffers_(schema_.size()) {}

Writer::~Writer() {
  if (fd_ >= 0) ::close(fd_);
}

bool Writer::usable() {
  if (closed_) {
    error_ = "parquet writer for '" + path_ + "': writer is closed";
    return false;
  }
  return !failed_;
}

bool Writer::reject(std::string message) {
  error_ = "parquet writer for '" + path_ + "': " + message;
  return false;
}

bool Writer::fail(std::string message) {
  error_ = std::move(message);
  failed_ = true;
  return false;
}

bool Writer::write_bytes(std::span<const uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write '" + path_ + "': " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  offset_ += static_cast<int64_t>(bytes.size());
  return true;
}

bool Writer::append_row(std::span<const Cell> row) {
  if (!usable()) return false;
  if (row.size() != schema_.size()) {
    return reject("a row has " + std::to_string(row.size()) + " cells, the schema " +
                  std::to_string(schema_.size()) + " columns");
  }
  for (std::size_t i = 0; i < row.size(); ++i) {
    const ColumnSpec& c = schema_[i];
    const Cell& cell = row[i];
    bool ok = false;
    switch (c.type) {
      case ColumnType::kFloat32:
        ok = std::holds_alternative<float>(cell);
        break;
      case ColumnType::kInt64:
        ok = std::holds_alternative<int64_t>(cell);
        break;
      case ColumnType::kFloat32List:
      case ColumnType::kInt64List: {
        const auto* floats = std::get_if<std::span<const float>>(&cell);
        const auto* ints = std::get_if<std::span<const int64_t>>(&cell);
        ok = c.type == ColumnType::kFloat32List ? floats != nullptr : ints != nullptr;
        const std::size_t size = floats ? floats->size() : ints ? ints->size() : 0;
        if (ok && size != static_cast<std::size_t>(c.list_size)) {
          return reject(column_label(i, c) + ": a row holds " + std::to_string(size) +
                        " values, the column " + std::to_string(c.list_size));
        }
        break;
      }
    }
    if (!ok)
      return reject(column_label(i, c) + ": the cell is not a " + std::string(to_string(c.type)));
  }
  for (std::size_t i = 0; i < row.size(); ++i) {
    ColumnBuffer& b = buffers_[i];
    if (const auto* f = std::get_if<float>(&row[i])) {
      b.floats.push_back(*f);
    } else if (const auto* v = std::get_if<int64_t>(&row[i])) {
      b.ints.push_back(*v);
    } else if (const auto* floats = std::get_if<std::span<const float>>(&row[i])) {
      b.floats.insert(b.floats.end(), floats->begin(), floats->end());
    } else {
      const auto ints = std::get<std::span<const int64_t>>(row[i]);
      b.ints.insert(b.ints.end(), ints.begin(), ints.end());
    }
  }
  ++rows_buffered_;
  ++rows_total_;
  if (rows_buffered_ >= options_.row_group_rows) return flush_row_group();
  return true;
}

bool Writer::append_columns(int64_t rows, std::span<const ColumnValues> columns) {
  if (!usable()) return false;
  if (rows < 0) return reject("a batch of " + std::to_string(rows) + " rows");
  if (columns.size() != schema_.size()) {
    return reject("a batch has " + std::to_string(columns.size()) + " columns, the schema " +
                  std::to_string(schema_.size()));
  }
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const ColumnSpec& c = schema_[i];
    const std::size_t want = static_cast<std::size_t>(rows) *
                             static_cast<std::size_t>(is_list(c.type) ? c.list_size : 1);
    std::size_t have = 0;
    bool ok = false;
    if (const auto* f = std::get_if<std::span<const float>>(&columns[i])) {
      ok = !is_int64(c.type);
      have = f->size();
    } else {
      ok = is_int64(c.type);
      have = std::get<std::span<const int64_t>>(columns[i]).size();
    }
    if (!ok)
      return reject(column_label(i, c) + ": the batch is not of " + std::string(to_string(c.type)));
    if (have != want) {
      return reject(column_label(i, c) + ": the batch holds " + std::to_string(have) + " values, " +
                    std::to_string(rows) + " rows need " + std::to_string(want));
    }
  }
  int64_t done = 0;
  while (done < rows) {
    const int64_t take = std::min(rows - done, options_.row_group_rows - rows_buffered_);
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const ColumnSpec& c = schema_[i];
      const int64_t per_row = is_list(c.type) ? c.list_size : 1;
      const auto from = static_cast<std::size_t>(done * per_row);
      const auto count = static_cast<std::size_t>(take * per_row);
      if (const auto* f = std::get_if<std::span<const float>>(&columns[i])) {
        const auto part = f->subspan(from, count);
        buffers_[i].floats.insert(buffers_[i].floats.end(), part.begin(), part.end());
      } else {
        const auto part = std::get<std::span<const int64_t>>(columns[i]).subspan(from, count);
        buffers_[i].ints.insert(buffers_[i].ints.end(), part.begin(), part.end());
      }
    }
    done += take;
    rows_buffered_ += take;
    rows_total_ += take;
    if (rows_buffered_ >= options_.row_group_rows && !flush_row_group()) return false;
  }
  return true;
}

bool Writer::flush_row_group() {
  if (rows_buffered_ == 0) return true;
  const ChunkEncoding encoding{options_.compression, options_.zstd_level, options_.page_values};
  format::RowGroup group;
  group.num_rows = rows_buffered_;
  group.file_offset = offset_;
  group.total_compressed_size = 0;
  if (groups_.size() <= 32767) group.ordinal = static_cast<int16_t>(groups_.size());
  for (std::size_t i = 0; i < schema_.size(); ++i) {
    EncodedChunk chunk;
    try {
      chunk = is_int64(schema_[i].type)
                  ? encode_int64_chunk(schema_[i], rows_buffered_, buffers_[i].ints, encoding)
                  : encode_float_chunk(schema_[i], rows_buffered_, buffers_[i].floats, encoding);
    } catch (const ParquetError& e) {
      return fail("parquet writer for '" + path_ + "': " + column_label(i, schema_[i]) + ": " +
                  e.what());
    }
    chunk.metadata.data_page_offset = offset_;
    if (!write_bytes(chunk.bytes)) return false;
    group.total_byte_size += chunk.metadata.total_uncompressed_size;
    *group.total_compressed_size += chunk.metadata.total_compressed_size;
    format::ColumnChunk column;
    column.file_offset = 0;  // deprecated; 0 = no ColumnMetaData outside the footer
    column.meta_data = std::move(chunk.metadata);
    group.columns.push_back(std::move(column));
    buffers_[i].floats.clear();
    buffers_[i].ints.clear();
  }
  groups_.push_back(std::move(group));
  rows_buffered_ = 0;
  return true;
}

bool Writer::write_footer() {
  format::FileMetaData m;
  m.version = format::kFileVersion;
  m.schema = schema_elements(schema_);
  m.num_rows = rows_total_;
  m.row_groups = groups_;
  m.key_value_metadata = options_.key_value_metadata;
  m.created_by = created_by();
  m.column_orders_type_order = static_cast<int32_t>(schema_.size());  // one leaf per column
  const std::vector<uint8_t> footer = format::encode_file_metadata(m);
  uint8_t tail[8];
  const auto length = static_cast<uint32_t>(footer.size());
  for (int b = 0; b < 4; ++b) tail[b] = static_cast<uint8_t>(length >> (8 * b));
  std::memcpy(tail + 4, format::kMagic.data(), 4);
  return write_bytes(footer) && write_bytes(tail);
}

bool Writer::close() {
  if (!usable()) return false;
  closed_ = true;
  bool ok = flush_row_group() && write_footer();
  if (ok && options_.fsync_on_close && ::fsync(fd_) != 0) {
    ok = fail("fsync '" + path_ + "': " + std::strerror(errno));
  }
  if (::close(fd_) != 0 && ok) {
    ok = fail("close '" + path_ + "': " + std::strerror(errno));
  }
  fd_ = -1;
  return ok;
}

}  // namespace egomi::parquet
