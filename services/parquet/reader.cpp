// Reader of the egomi::parquet subset (see reader.hpp): footer, schema mapping, page walk.
#include "services/parquet/reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstring>

#include "services/parquet/compression.hpp"
#include "services/parquet/file_metadata.hpp"
#include "services/parquet/format.hpp"
#include "services/parquet/parquet_error.hpp"
#include "services/parquet/rle_hybrid.hpp"

namespace egomi::parquet {
namespace {

static_assert(std::endian::native == std::endian::little,
              "PLAIN values are copied straight into memory: little-endian hosts only");

uint32_t le32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

std::string label(std::size_t index, const std::string& name) {
  return "column " + std::to_string(index) + " '" + name + "'";
}

// Maps the flattened schema onto our column types; throws ParquetError for anything else.
std::vector<ColumnSpec> map_schema(const std::vector<format::SchemaElement>& schema) {
  if (schema.empty()) throw ParquetError("the schema is empty");
  const format::SchemaElement& root = schema[0];
  if (root.type || !root.num_children) throw ParquetError("the schema root is not a group");
  std::vector<ColumnSpec> out;
  std::size_t i = 1;
  for (int32_t c = 0; c < *root.num_children; ++c) {
    if (i >= schema.size()) throw ParquetError("the schema ends before its root's children");
    const format::SchemaElement& e = schema[i];
    const std::string where = label(out.size(), e.name);
    if (e.repetition_type != format::kRequired) {
      throw ParquetError(where + ": only required (non-null) columns are supported");
    }
    if (e.type) {
      if (e.logical_type || e.converted_type) {
        throw ParquetError(where + ": logical or converted types are not supported on leaves");
      }
      if (*e.type == format::kTypeFloat) {
        out.push_back({e.name, ColumnType::kFloat32, 0});
      } else if (*e.type == format::kTypeInt64) {
        out.push_back({e.name, ColumnType::kInt64, 0});
      } else {
        throw ParquetError(where + ": physical type " + std::to_string(*e.type) +
                           " is not supported (FLOAT and INT64 only)");
      }
      i += 1;
      continue;
    }
    // A LIST group: required group <name> (LIST) {
    //   repeated group list { required float|int64 element; } }
    const bool list_group = e.logical_type == format::kLogicalList ||
                            (!e.logical_type && e.converted_type == format::kConvertedList);
    if (!list_group || e.num_children != 1 || i + 2 >= schema.size()) {
      throw ParquetError(where + ": only LIST groups of one repeated group are supported");
    }
    const format::SchemaElement& list = schema[i + 1];
    const format::SchemaElement& element = schema[i + 2];
    if (list.type || list.repetition_type != format::kRepeated || list.num_children != 1 ||
        list.logical_type || list.converted_type) {
      throw ParquetError(where + ": the LIST's middle level must be a repeated group of one field");
    }
    if ((element.type != format::kTypeFloat && element.type != format::kTypeInt64) ||
        element.repetition_type != format::kRequired || element.logical_type ||
        element.converted_type || element.num_children) {
      throw ParquetError(where + ": only lists of required FLOAT or INT64 elements are supported");
    }
    out.push_back(
        {e.name,
         element.type == format::kTypeInt64 ? ColumnType::kInt64List : ColumnType::kFloat32List,
         0});
    i += 3;
  }
  if (i != schema.size()) throw ParquetError("the schema has elements outside its root");
  return out;
}

struct ChunkContext {
  std::span<const uint8_t> file;
  std::size_t data_end = 0;  // where the footer starts
};

// Reads one column chunk's pages into column; returns the number of rows it held.
int64_t read_chunk(const ChunkContext& ctx, const format::ColumnChunk& chunk, ColumnData& column,
                   const std::string& where, int64_t* pages, Compression* codec_out) {
  if (chunk.file_path) throw ParquetError(where + ": column data in another file is not supported");
  if (chunk.encrypted) throw ParquetError(where + ": encrypted columns are not supported");
  if (!chunk.meta_data) throw ParquetError(where + ": the column chunk has no meta_data");
  const format::ColumnMetaData& m = *chunk.meta_data;
  const bool list = is_list(column.spec.type);
  const bool ints = is_int64(column.spec.type);
  const std::size_t width = ints ? 8 : 4;  // PLAIN bytes per value
  const int32_t want_type = ints ? format::kTypeInt64 : format::kTypeFloat;
  if (m.type != want_type) throw ParquetError(where + ": chunk type disagrees with the schema");
  const std::vector<std::string> want_path =
      list ? std::vector<std::string>{column.spec.name, "list", "element"}
           : std::vector<std::string>{column.spec.name};
  if (m.path_in_schema != want_path)
    throw ParquetError(where + ": path_in_schema disagrees with the schema");
  Compression codec;
  if (m.codec == format::kCodecUncompressed) {
    codec = Compression::kNone;
  } else if (m.codec == format::kCodecZstd) {
    codec = Compression::kZstd;
  } else {
    throw ParquetError(where + ": compression codec " + std::to_string(m.codec) +
                       " is not supported (UNCOMPRESSED and ZSTD only)");
  }
  *codec_out = codec;
  for (int32_t e : m.encodings) {
    if (e != format::kEncodingPlain && e != format::kEncodingRle) {
      throw ParquetError(where + ": encoding " + std::to_string(e) +
                         " is not supported (PLAIN and RLE only)");
    }
  }
  if (m.dictionary_page_offset || m.index_page_offset) {
    throw ParquetError(where + ": dictionary and index pages are not supported");
  }
  if (m.data_page_offset < 4 || m.total_compressed_size < 0 ||
      static_cast<uint64_t>(m.data_page_offset) > ctx.data_end ||
      static_cast<uint64_t>(m.total_compressed_size) >
          ctx.data_end - static_cast<uint64_t>(m.data_page_offset)) {
    throw ParquetError(where + ": the column chunk lies outside the file's data");
  }
  if (m.num_values < 0) throw ParquetError(where + ": negative num_values");

  std::size_t pos = static_cast<std::size_t>(m.data_page_offset);
  const std::size_t end = pos + static_cast<std::size_t>(m.total_compressed_size);
  int64_t values_seen = 0;
  int64_t rows = 0;
  int64_t row_length = -1;  // values of the list row being read (-1: none yet)
  auto finish_list_row = [&]() {
    if (row_length < 0) return;
    if (column.spec.list_size == 0) {
      if (row_length == 0) throw ParquetError(where + ": empty lists are not supported");
      column.spec.list_size = static_cast<int>(row_length);
    } else if (row_length != column.spec.list_size) {
      throw ParquetError(where + ": list lengths vary (" + std::to_string(column.spec.list_size) +
                         " and " + std::to_string(row_length) +
                         "); only fixed-length lists are supported");
    }
  };
  while (pos < end) {
    std::size_t header_size = 0;
    const format::PageHeader h =
        format::decode_page_header(ctx.file.subspan(pos, end - pos), &header_size);
    const std::string page_where = where + ", page at byte " + std::to_string(pos);
    pos += header_size;
    if (h.type != format::kPageData || !h.data_page_header) {
      throw ParquetError(page_where + ": page type " + std::to_string(h.type) +
                         " is not supported (DATA_PAGE v1 only)");
    }
    const format::DataPageHeader& d = *h.data_page_header;
    if (d.encoding != format::kEncodingPlain) {
      throw ParquetError(page_where + ": value encoding " + std::to_string(d.encoding) +
                         " is not supported (PLAIN only)");
    }
    if (list && (d.definition_level_encoding != format::kEncodingRle ||
                 d.repetition_level_encoding != format::kEncodingRle)) {
      throw ParquetError(page_where + ": level encodings other than RLE are not supported");
    }
    if (h.compressed_page_size < 0 ||
        static_cast<std::size_t>(h.compressed_page_size) > end - pos) {
      throw ParquetError(page_where + ": the page runs past its column chunk");
    }
    if (h.uncompressed_page_size < 0 || h.uncompressed_page_size > kMaxPageBytes) {
      throw ParquetError(page_where + ": uncompressed size " +
                         std::to_string(h.uncompressed_page_size) + " is outside 0.." +
                         std::to_string(kMaxPageBytes));
    }
    if (d.num_values < 0) throw ParquetError(page_where + ": negative num_values");
    const std::vector<uint8_t> body = decompress_page(
        codec, ctx.file.subspan(pos, static_cast<std::size_t>(h.compressed_page_size)),
        static_cast<std::size_t>(h.uncompressed_page_size));
    pos += static_cast<std::size_t>(h.compressed_page_size);
    ++*pages;

    const auto count = static_cast<std::size_t>(d.num_values);
    std::size_t at = 0;
    std::size_t present = count;
    if (list) {
      // In the subset every level belongs to a present value of `width` bytes: bound the
      // level count by the page size before decoding (a corrupt count cannot make us
      // allocate more).
      if (count > body.size() / width)
        throw ParquetError(page_where + ": more levels than the page has values for");
      std::vector<uint8_t> level_sets[2];
      for (auto& levels : level_sets) {
        if (body.size() - at < 4) throw ParquetError(page_where + ": truncated level length");
        const uint32_t length = le32(body.data() + at);
        at += 4;
        if (length > body.size() - at)
          throw ParquetError(page_where + ": levels run past the page");
        try {
          levels = decode_levels(std::span(body).subspan(at, length), 1, count, 1);
        } catch (const ParquetError& e) {
          throw ParquetError(page_where + ": " + e.what());
        }
        at += length;
      }
      const std::vector<uint8_t>& rep = level_sets[0];
      const std::vector<uint8_t>& def = level_sets[1];
      present = 0;
      for (std::size_t k = 0; k < count; ++k) {
        if (rep[k] == 0) {
          finish_list_row();
          row_length = 0;
          ++rows;
        } else if (row_length < 0) {
          throw ParquetError(page_where + ": the column chunk starts inside a row");
        } else if (def[k] == 0) {
          throw ParquetError(page_where + ": an empty list continues a row");
        }
        if (def[k] == 1) {
          ++row_length;
          ++present;
        }
      }
    } else {
      rows += d.num_values;
    }
    if (body.size() - at != present * width) {
      throw ParquetError(page_where + ": " + std::to_string(body.size() - at) +
                         " value bytes for " + std::to_string(present) + " values");
    }
    if (ints) {
      const std::size_t old = column.ints.size();
      column.ints.resize(old + present);
      std::memcpy(column.ints.data() + old, body.data() + at, present * width);
    } else {
      const std::size_t old = column.floats.size();
      column.floats.resize(old + present);
      std::memcpy(column.floats.data() + old, body.data() + at, present * width);
    }
    values_seen += d.num_values;
  }
  if (list) finish_list_row();
  if (values_seen != m.num_values) {
    throw ParquetError(where + ": pages hold " + std::to_string(values_seen) +
                       " values, metadata says " + std::to_string(m.num_values));
  }
  return rows;
}

ParquetFile read_all(std::span<const uint8_t> file) {
  if (file.size() < 12) {
    throw ParquetError("too short for a Parquet file (" + std::to_string(file.size()) + " bytes)");
  }
  if (std::memcmp(file.data(), format::kMagic.data(), 4) != 0) {
    throw ParquetError("does not start with the magic PAR1");
  }
  const uint8_t* tail = file.data() + file.size() - 4;
  if (std::memcmp(tail, "PARE", 4) == 0) throw ParquetError("encrypted footers are not supported");
  if (std::memcmp(tail, format::kMagic.data(), 4) != 0) {
    throw ParquetError("does not end with the magic PAR1 (truncated?)");
  }
  const uint32_t footer_length = le32(file.data() + file.size() - 8);
  if (footer_length > file.size() - 12) {
    throw ParquetError("footer length " + std::to_string(footer_length) + " exceeds the file's " +
                       std::to_string(file.size()) + " bytes");
  }
  const std::size_t footer_start = file.size() - 8 - footer_length;
  format::FileMetaData m;
  try {
    m = format::decode_file_metadata(file.subspan(footer_start, footer_length));
  } catch (const ParquetError& e) {
    throw ParquetError(std::string("footer: ") + e.what());
  }
  if (m.encrypted) throw ParquetError("encrypted files are not supported");
  if (m.version != 1 && m.version != 2)
    throw ParquetError("unknown format version " + std::to_string(m.version));
  if (m.num_rows < 0) throw ParquetError("negative num_rows");

  ParquetFile out;
  out.key_value_metadata = std::move(m.key_value_metadata);
  out.created_by = m.created_by.value_or("");
  out.num_rows = m.num_rows;
  out.row_groups = static_cast<int64_t>(m.row_groups.size());
  for (ColumnSpec& spec : map_schema(m.schema)) out.columns.push_back({std::move(spec), {}, {}});

  const ChunkContext ctx{file, footer_start};
  int64_t rows_total = 0;
  for (std::size_t g = 0; g < m.row_groups.size(); ++g) {
    const format::RowGroup& group = m.row_groups[g];
    if (group.columns.size() != out.columns.size()) {
      throw ParquetError("row group " + std::to_string(g) + " has " +
                         std::to_string(group.columns.size()) + " columns, the schema " +
                         std::to_string(out.columns.size()));
    }
    if (group.num_rows < 0)
      throw ParquetError("row group " + std::to_string(g) + ": negative num_rows");
    for (std::size_t c = 0; c < out.columns.size(); ++c) {
      const std::string where =
          "row group " + std::to_string(g) + ", " + label(c, out.columns[c].spec.name);
      Compression codec = Compression::kNone;
      const int64_t rows =
          read_chunk(ctx, group.columns[c], out.columns[c], where, &out.data_pages, &codec);
      if (g == 0 && c == 0) out.compression = codec;
      if (rows != group.num_rows) {
        throw ParquetError(where + ": holds " + std::to_string(rows) + " rows, the row group " +
                           std::to_string(group.num_rows));
      }
    }
    rows_total += group.num_rows;
  }
  if (rows_total != m.num_rows) {
    throw ParquetError("row groups hold " + std::to_string(rows_total) + " rows, the footer says " +
                       std::to_string(m.num_rows));
  }
  return out;
}

}  // namespace

int ParquetFile::find(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].spec.name == name) return static_cast<int>(i);
  }
  return -1;
}

std::optional<ParquetFile> read_parquet_bytes(std::span<const uint8_t> bytes,
                                              const std::string& name, std::string* error) {
  try {
    return read_all(bytes);
  } catch (const ParquetError& e) {
    if (error) *error = "parquet file '" + name + "': " + e.what();
  } catch (const std::bad_alloc&) {
    if (error) *error = "parquet file '" + name + "': out of memory while decoding";
  }
  return std::nullopt;
}

std::optional<ParquetFile> read_parquet_file(const std::string& path, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (error) *error = "open '" + path + "': " + std::strerror(errno);
    return std::nullopt;
  }
  std::vector<uint8_t> bytes;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && st.st_size > 0) bytes.reserve(static_cast<std::size_t>(st.st_size));
  uint8_t buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (error) *error = "read '" + path + "': " + std::strerror(errno);
      ::close(fd);
      return std::nullopt;
    }
    if (n == 0) break;
    bytes.insert(bytes.end(), buffer, buffer + n);
  }
  ::close(fd);
  return read_parquet_bytes(bytes, path, error);
}

}  // namespace egomi::parquet
