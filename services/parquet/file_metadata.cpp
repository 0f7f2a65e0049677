// Compact-protocol encoders and decoders of the parquet.thrift subset (see file_metadata.hpp).
// Field ids are those of parquet-format's parquet.thrift.
#include "services/parquet/file_metadata.hpp"

#include "services/parquet/parquet_error.hpp"
#include "services/parquet/thrift_compact.hpp"

namespace egomi::parquet::format {
namespace {

using thrift::CompactReader;
using thrift::CompactWriter;
using thrift::CType;

// ---- encoding ----------------------------------------------------------------------------

void put_schema_element(const SchemaElement& e, CompactWriter& w) {
  w.begin_struct_element();
  if (e.type) w.field_i32(1, *e.type);
  if (e.type_length) w.field_i32(2, *e.type_length);
  if (e.repetition_type) w.field_i32(3, *e.repetition_type);
  w.field_binary(4, e.name);
  if (e.num_children) w.field_i32(5, *e.num_children);
  if (e.converted_type) w.field_i32(6, *e.converted_type);
  if (e.logical_type) {
    w.field_struct(10);               // union LogicalType
    w.field_struct(*e.logical_type);  // the empty member struct (ListType)
    w.end_struct();
    w.end_struct();
  }
  w.end_struct();
}

void put_statistics(const Statistics& s, CompactWriter& w) {
  if (s.null_count) w.field_i64(3, *s.null_count);
  if (s.max_value) w.field_binary(5, *s.max_value);
  if (s.min_value) w.field_binary(6, *s.min_value);
  if (s.nan_count) w.field_i64(9, *s.nan_count);
}

void put_column_metadata(const ColumnMetaData& m, CompactWriter& w) {
  w.field_i32(1, m.type);
  w.field_list(2, CType::kI32, m.encodings.size());
  for (int32_t e : m.encodings) w.element_i32(e);
  w.field_list(3, CType::kBinary, m.path_in_schema.size());
  for (const auto& p : m.path_in_schema) w.element_binary(p);
  w.field_i32(4, m.codec);
  w.field_i64(5, m.num_values);
  w.field_i64(6, m.total_uncompressed_size);
  w.field_i64(7, m.total_compressed_size);
  w.field_i64(9, m.data_page_offset);
  if (m.index_page_offset) w.field_i64(10, *m.index_page_offset);
  if (m.dictionary_page_offset) w.field_i64(11, *m.dictionary_page_offset);
  if (m.statistics) {
    w.field_struct(12);
    put_statistics(*m.statistics, w);
    w.end_struct();
  }
}

void put_row_group(const RowGroup& g, CompactWriter& w) {
  w.begin_struct_element();
  w.field_list(1, CType::kStruct, g.columns.size());
  for (const ColumnChunk& c : g.columns) {
    w.begin_struct_element();
    if (c.file_path) w.field_binary(1, *c.file_path);
    w.field_i64(2, c.file_offset);
    if (c.meta_data) {
      w.field_struct(3);
      put_column_metadata(*c.meta_data, w);
      w.end_struct();
    }
    w.end_struct();
  }
  w.field_i64(2, g.total_byte_size);
  w.field_i64(3, g.num_rows);
  if (g.file_offset) w.field_i64(5, *g.file_offset);
  if (g.total_compressed_size) w.field_i64(6, *g.total_compressed_size);
  if (g.ordinal) {
    w.field(7, CType::kI16);
    w.varint(thrift::zigzag_encode(*g.ordinal));
  }
  w.end_struct();
}

// ---- decoding ----------------------------------------------------------------------------

void expect(const CompactReader::Field& f, CType type, const char* what) {
  const bool both_bool = (type == CType::kBoolTrue || type == CType::kBoolFalse) &&
                         (f.type == CType::kBoolTrue || f.type == CType::kBoolFalse);
  if (f.type != type && !both_bool) {
    throw ParquetError(std::string("thrift: field ") + what + " has wire type " +
                       std::to_string(static_cast<int>(f.type)) + ", expected " +
                       std::to_string(static_cast<int>(type)));
  }
}

void require(bool seen, const char* what) {
  if (!seen) {
    throw ParquetError(std::string("thrift: required field ") + what + " is missing");
  }
}

int16_t read_i16(CompactReader& r) {
  const int32_t v = r.read_i32();
  if (v < -32768 || v > 32767) throw ParquetError("thrift: i16 out of range");
  return static_cast<int16_t>(v);
}

// Reads a union: returns the id of its (first) set member and skips the member's value.
std::optional<int16_t> read_union_member(CompactReader& r) {
  std::optional<int16_t> member;
  r.begin_struct();
  for (auto f = r.read_field(); f.type != CType::kStop; f = r.read_field()) {
    if (!member) member = f.id;
    r.skip(f.type);
  }
  r.end_struct();
  return member;
}

SchemaElement read_schema_element(CompactReader& r) {
  SchemaElement e;
  bool has_name = false;
  r.begin_struct();
  for (auto f = r.read_field(); f.type != CType::kStop; f = r.read_field()) {
    switch (f.id) {
      case 1:
        expect(f, CType::kI32, "SchemaElement.type");
        e.type = r.read_i32();
        break;
      case 2:
        expect(f, CType::kI32, "SchemaElement.type_length");
        e.type_length = r.read_i32();
        break;
      case 3:
        expect(f, CType::kI32, "SchemaElement.repetition_type");
        e.repetition_type = r.read_i32();
        break;
      case 4:
        expect(f, CType::kBinary, "SchemaElement.name");
        e.name = r.read_binary();
        has_name = true;
        break;
      case 5:
        expect(f, CType::kI32, "SchemaElement.num_children");
        e.num_children = r.read_i32();
        break;
      case 6:
        expect(f, CType::kI32, "SchemaElement.converted_type");
        e.converted_type = r.read_i32();
        break;
      case 10:
        expect(f, CType::kStruct, "SchemaElement.logicalType");
        e.logical_type = read_union_member(r);
        if (!e.logical_type) e.logical_type = 0;  // an empty union: set but unknown
        break;
      default:
        r.skip(f.type);
        break;
    }
  }
  r.end_struct();
  require(has_name, "SchemaElement.name");
  return e;
}

Statistics read_statistics(CompactReader& r) {
  Statistics s;
  r.begin_struct();
  for (auto f = r.read_field(); f.type != CType::kStop; f = r.read_field()) {
    switch (f.id) {
      case 3:
        expect(f, CType::kI64, "Statistics.null_count");
        s.null_count = r.read_i64();
        break;
      case 5:
        expect(f, CType::kBinary, "Statistics.max_value");
        s.max_value = r.read_binary();
        break;
      case 6:
        expect(f, CType::kBinary, "Statistics.min_value");
        s.min_value = r.read_binary();
        break;
      case 9:
        expect(f, CType::kI64, "Statistics.nan_count");
        s.nan_count = r.read_i64();
        break;
      default:
        r.skip(f.type);
        break;
    }
  }
  r.end_struct();
  return s;
}

ColumnMetaData read_column_metadata(CompactReader& r) {
  ColumnMetaData m;
  bool seen[10] = {};
  r.begin_struct();
  for (auto f = r.read_field(); f.type != CType::kStop; f = r.read_field()) {
    if (f.id >= 1 && f.id <= 9) seen[f.id] = true;
    switch (f.id) {
      case 1:
        expect(f, CType::kI32, "ColumnMetaData.type");
        m.type = r.read_i32();
        break;
      case 2: {
        expect(f, CType::kList, "ColumnMetaData.encodings");
        const auto h = r.read_list_header();
        if (h.element_type != CType::kI32)
          throw ParquetError("thrift: encodings is not a list<i32>");
        for (std::size_t i = 0; i < h.size; ++i) m.encodings.push_back(r.read_i32());
        break;
      }
      case 3: {
        expect(f, CType::kList, "ColumnMetaData.path_in_schema");
        const auto h = r.read_list_header();
        if (h.element_type != CType::kBinary)
          throw ParquetError("thrift: path_in_schema is not a list<string>");
        for (std::size_t i = 0; i < h.size; ++i) m.path_in_schema.push_back(r.read_binary());
        break;
      }
      case 4:
        expect(f, CType::kI32, "ColumnMetaData.codec");
        m.codec = r.read_i32();
        break;
      case 5:
        expect(f, CType::kI64, "ColumnMetaData.num_values");
        m.num_values = r.read_i64();
        break;
      case 6:
        expect(f, CType::kI64, "ColumnMetaData.total_uncompressed_size");
        m.total_uncompressed_size = r.read_i64();
        break;
      case 7:
        expect(f, CType::kI64, "ColumnMetaData.total_compressed_size");
        m.total_compressed_size = r.read_i64();
        break;
      case 9:
        expect(f, CType::kI64, "ColumnMetaData.data_page_offset");
        m.data_page_offset = r.read_i64();
        break;
      case 10:
        expect(f, CType::kI64, "ColumnMetaData.index_page_offset");
        m.index_page_offset = r.read_i64();
        break;
      case 11:
        expect(f, CType::kI64, "ColumnMetaData.dictionary_page_offset");
        m.dictionary_page_offset = r.read_i64();
        break;
      case 12:
        expect(f, CType::kStruct, "ColumnMetaData.statistics");
        m.statistics = read_statistics(r);
        break;
      default:
        r.skip(f.type);
        break;
    }
  }
  r.end_struct();
  require(seen[1], "ColumnMetaData.type");
  require(seen[2], "ColumnMetaData.encodings");
  require(seen[3], "ColumnMetaData.path_in_schema");
  require(seen[4], "ColumnMetaData.codec");
  require(seen[5], "ColumnMetaData.num_values");
  require(seen[6], "ColumnMetaData.total_uncompressed_size");
  require(seen[7], "ColumnMetaData.total_compressed_size");
  require(seen[9], "ColumnMetaData.data_page_offset");
  return m;
}

ColumnChunk read_column_chunk(CompactReader& r) {
  ColumnChunk c;
  r.begin_struct();
  for (auto f = r.read_field(); f.type != CType::kStop; f = r.read_field()) {
    switch (f.id) {
      case 1:
        expect(f, CType::kBinary, "ColumnChunk.file_path");
        c.file_path = r.read_binary();
        break;
      case 2:
        expect(f, CType::kI64, "ColumnChunk.file_offset");
        c.file_offset = r.read_i64();
        break;
      case 3:
        expect(f, CType::kStruct, "ColumnChunk.meta_data");
        c.meta_data = read_column_metadata(r);
        break;
      case 8:
      case 9:
        c.encrypted = true;
        r.skip(f.type);
        break;
      default:
        r.skip(f.type);
        break;
    }
  }
  r.end_struct();
  return c;
}

RowGroup read_row_group(CompactReader& r) {
  RowGroup g;
  bool has_columns = false, has_size = false, has_rows = false;
  r.begin_struct();
  for (auto f = r.read_field(); f.type != CType::kStop; f = r.read_field()) {
    switch (f.id) {
      case 1: {
        expect(f, CType::kList, "RowGroup.columns");
        const auto h = r.read_list_header();
        if (h.element_type != CType::kStruct)
          throw ParquetError("thrift: RowGroup.columns is not a list<struct>");
        for (std::size_t i = 0; i < h.size; ++i) g.columns.push_back(read_column_chunk(r));
        has_columns = true;
        break;
      }
      case 2:
        expect(f, CType::kI64, "RowGroup.total_byte_size");
        g.total_byte_size = r.read_i64();
        has_size = true;
        break;
      case 3:
        expect(f, CType::kI64, "RowGroup.num_rows");
        g.num_rows = r.read_i64();
        has_rows = true;
        break;
      case 5:
        expect(f, CType::kI64, "RowGroup.file_offset");
        g.file_offset = r.read_i64();
        break;
      case 6:
        expect(f, CType::kI64, "RowGroup.total_compressed_size");
        g.total_compressed_size = r.read_i64();
        break;
      case 7:
        expect(f, CType::kI16, "RowGroup.ordinal");
        g.ordinal = read_i16(r);
        break;
      default:
        r.skip(f.type);
        break;
    }
  }
  r.end_struct();
  require(has_columns, "RowGroup.columns");
  require(has_size, "RowGroup.total_byte_size");
  require(has_rows, "RowGroup.num_rows");
  return g;
}

}  // namespace

std::vector<uint8_t> encode_file_metadata(const FileMetaData& m) {
  std::vector<uint8_t> out;
  CompactWriter w(&out);
  w.field_i32(1, m.version);
  w.field_list(2, CType::kStruct, m.schema.size());
  for (const auto& e : m.schema) put_schema_element(e, w);
  w.field_i64(3, m.num_rows);
  w.field_list(4, CType::kStruct, m.row_groups.size());
  for (const auto& g : m.row_groups) put_row_group(g, w);
  if (!m.key_value_metadata.empty()) {
    w.field_list(5, CType::kStruct, m.key_value_metadata.size());
    for (const auto& [key, value] : m.key_value_metadata) {
      w.begin_struct_element();
      w.field_binary(1, key);
      w.field_binary(2, value);
      w.end_struct();
    }
  }
  if (m.created_by) w.field_binary(6, *m.created_by);
  if (m.column_orders_type_order > 0) {
    w.field_list(7, CType::kStruct, static_cast<std::size_t>(m.column_orders_type_order));
    for (int32_t i = 0; i < m.column_orders_type_order; ++i) {
      w.begin_struct_element();  // union ColumnOrder
      w.field_struct(1);         // TYPE_ORDER: empty TypeDefinedOrder
      w.end_struct();
      w.end_struct();
    }
  }
  w.end_struct();
  return out;
}

FileMetaData decode_file_metadata(std::span<const uint8_t> bytes) {
  FileMetaData m;
  m.column_orders_type_order = 0;
  bool has_version = false, has_schema = false, has_rows = false, has_groups = false;
  CompactReader r(bytes);
  for (auto f = r.read_field(); f.type != CType::kStop; f = r.read_field()) {
    switch (f.id) {
      case 1:
        expect(f, CType::kI32, "FileMetaData.version");
        m.version = r.read_i32();
        has_version = true;
        break;
      case 2: {
        expect(f, CType::kList, "FileMetaData.schema");
        const auto h = r.read_list_header();
        if (h.element_type != CType::kStruct)
          throw ParquetError("thrift: schema is not a list<struct>");
        for (std::size_t i = 0; i < h.size; ++i) m.schema.push_back(read_schema_element(r));
        has_schema = true;
        break;
      }
      case 3:
        expect(f, CType::kI64, "FileMetaData.num_rows");
        m.num_rows = r.read_i64();
        has_rows = true;
        break;
      case 4: {
        expect(f, CType::kList, "FileMetaData.row_groups");
        const auto h = r.read_list_header();
        if (h.element_type != CType::kStruct)
          throw ParquetError("thrift: row_groups is not a list<struct>");
        for (std::size_t i = 0; i < h.size; ++i) m.row_groups.push_back(read_row_group(r));
        has_groups = true;
        break;
      }
      case 5: {
        expect(f, CType::kList, "FileMetaData.key_value_metadata");
        const auto h = r.read_list_header();
        if (h.element_type != CType::kStruct)
          throw ParquetError("thrift: key_value_metadata is not a list<struct>");
        for (std::size_t i = 0; i < h.size; ++i) {
          std::pair<std::string, std::string> kv;
          bool has_key = false;
          r.begin_struct();
          for (auto g = r.read_field(); g.type != CType::kStop; g = r.read_field()) {
            if (g.id == 1) {
              expect(g, CType::kBinary, "KeyValue.key");
              kv.first = r.read_binary();
              has_key = true;
            } else if (g.id == 2) {
              expect(g, CType::kBinary, "KeyValue.value");
              kv.second = r.read_binary();
            } else
              r.skip(g.type);
          }
          r.end_struct();
          require(has_key, "KeyValue.key");
          m.key_value_metadata.push_back(std::move(kv));
        }
        break;
      }
      case 6:
        expect(f, CType::kBinary, "FileMetaData.created_by");
        m.created_by = r.read_binary();
        break;
      case 7: {
        expect(f, CType::kList, "FileMetaData.column_orders");
        const auto h = r.read_list_header();
        if (h.element_type != CType::kStruct)
          throw ParquetError("thrift: column_orders is not a list<struct>");
        for (std::size_t i = 0; i < h.size; ++i) {
          if (read_union_member(r) == 1) ++m.column_orders_type_order;
        }
        break;
      }
      case 8:
        m.encrypted = true;
        r.skip(f.type);
        break;
      default:
        r.skip(f.type);
        break;
    }
  }
  require(has_version, "FileMetaData.version");
  require(has_schema, "FileMetaData.schema");
  require(has_rows, "FileMetaData.num_rows");
  require(has_groups, "FileMetaData.row_groups");
  if (r.position() != bytes.size()) {
    throw ParquetError("thrift: " + std::to_string(bytes.size() - r.position()) +
                       " stray bytes after FileMetaData");
  }
  return m;
}

void encode_page_header(const PageHeader& h, std::vector<uint8_t>* out) {
  CompactWriter w(out);
  w.field_i32(1, h.type);
  w.field_i32(2, h.uncompressed_page_size);
  w.field_i32(3, h.compressed_page_size);
  if (h.data_page_header) {
    const DataPageHeader& d = *h.data_page_header;
    w.field_struct(5);
    w.field_i32(1, d.num_values);
    w.field_i32(2, d.encoding);
    w.field_i32(3, d.definition_level_encoding);
    w.field_i32(4, d.repetition_level_encoding);
    w.end_struct();
  }
  w.end_struct();
}

PageHeader decode_page_header(std::span<const uint8_t> bytes, std::size_t* header_size) {
  PageHeader h;
  bool seen[4] = {};
  CompactReader r(bytes);
  for (auto f = r.read_field(); f.type != CType::kStop; f = r.read_field()) {
    if (f.id >= 1 && f.id <= 3) seen[f.id] = true;
    switch (f.id) {
      case 1:
        expect(f, CType::kI32, "PageHeader.type");
        h.type = r.read_i32();
        break;
      case 2:
        expect(f, CType::kI32, "PageHeader.uncompressed_page_size");
        h.uncompressed_page_size = r.read_i32();
        break;
      case 3:
        expect(f, CType::kI32, "PageHeader.compressed_page_size");
        h.compressed_page_size = r.read_i32();
        break;
      case 5: {
        expect(f, CType::kStruct, "PageHeader.data_page_header");
        DataPageHeader d;
        bool dseen[5] = {};
        r.begin_struct();
        for (auto g = r.read_field(); g.type != CType::kStop; g = r.read_field()) {
          if (g.id >= 1 && g.id <= 4) {
            expect(g, CType::kI32, "DataPageHeader field");
            dseen[g.id] = true;
          }
          switch (g.id) {
            case 1:
              d.num_values = r.read_i32();
              break;
            case 2:
              d.encoding = r.read_i32();
              break;
            case 3:
              d.definition_level_encoding = r.read_i32();
              break;
            case 4:
              d.repetition_level_encoding = r.read_i32();
              break;
            default:
              r.skip(g.type);
              break;
          }
        }
        r.end_struct();
        require(dseen[1], "DataPageHeader.num_values");
        require(dseen[2], "DataPageHeader.encoding");
        require(dseen[3], "DataPageHeader.definition_level_encoding");
        require(dseen[4], "DataPageHeader.repetition_level_encoding");
        h.data_page_header = d;
        break;
      }
      default:
        r.skip(f.type);
        break;
    }
  }
  require(seen[1], "PageHeader.type");
  require(seen[2], "PageHeader.uncompressed_page_size");
  require(seen[3], "PageHeader.compressed_page_size");
  *header_size = r.position();
  return h;
}

}  // namespace egomi::parquet::format
