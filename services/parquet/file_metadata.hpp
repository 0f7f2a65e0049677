// The subset of parquet.thrift's structs this library writes and reads (FileMetaData and
// what it holds, PageHeader), with their compact-protocol encoders and decoders.
//
// Decoders skip fields they do not know, but keep what a reader needs to reject files
// outside our subset (logical types, dictionary pages, external column files, encryption).
// They throw ParquetError on malformed bytes or a missing required field.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "services/parquet/format.hpp"

namespace egomi::parquet::format {

struct SchemaElement {
  std::optional<int32_t> type;
  std::optional<int32_t> type_length;
  std::optional<int32_t> repetition_type;
  std::string name;
  std::optional<int32_t> num_children;
  std::optional<int32_t> converted_type;
  // Field id of the LogicalType union member that is set (3 = LIST), if any.
  std::optional<int16_t> logical_type;
};

struct Statistics {
  std::optional<std::string> max_value;  // PLAIN bytes
  std::optional<std::string> min_value;
  std::optional<int64_t> null_count;
  std::optional<int64_t> nan_count;
};

struct ColumnMetaData {
  int32_t type = 0;
  std::vector<int32_t> encodings;
  std::vector<std::string> path_in_schema;
  int32_t codec = 0;
  int64_t num_values = 0;
  int64_t total_uncompressed_size = 0;
  int64_t total_compressed_size = 0;
  int64_t data_page_offset = 0;
  std::optional<int64_t> index_page_offset;
  std::optional<int64_t> dictionary_page_offset;
  std::optional<Statistics> statistics;
};

struct ColumnChunk {
  std::optional<std::string> file_path;  // set only when data lives in another file
  int64_t file_offset = 0;
  std::optional<ColumnMetaData> meta_data;
  bool encrypted = false;  // crypto_metadata or encrypted_column_metadata present
};

struct RowGroup {
  std::vector<ColumnChunk> columns;
  int64_t total_byte_size = 0;
  int64_t num_rows = 0;
  std::optional<int64_t> file_offset;
  std::optional<int64_t> total_compressed_size;
  std::optional<int16_t> ordinal;
};

struct FileMetaData {
  int32_t version = kFileVersion;
  std::vector<SchemaElement> schema;
  int64_t num_rows = 0;
  std::vector<RowGroup> row_groups;
  std::vector<std::pair<std::string, std::string>> key_value_metadata;
  std::optional<std::string> created_by;
  // One TYPE_ORDER entry per leaf column when written (min/max statistics need it).
  int32_t column_orders_type_order = 0;
  bool encrypted = false;  // encryption_algorithm present
};

struct DataPageHeader {
  int32_t num_values = 0;
  int32_t encoding = 0;
  int32_t definition_level_encoding = 0;
  int32_t repetition_level_encoding = 0;
};

struct PageHeader {
  int32_t type = 0;
  int32_t uncompressed_page_size = 0;
  int32_t compressed_page_size = 0;
  std::optional<DataPageHeader> data_page_header;
};

std::vector<uint8_t> encode_file_metadata(const FileMetaData& metadata);
FileMetaData decode_file_metadata(std::span<const uint8_t> bytes);

void encode_page_header(const PageHeader& header, std::vector<uint8_t>* out);
// Decodes a page header at the start of bytes; *header_size receives its encoded size.
PageHeader decode_page_header(std::span<const uint8_t> bytes, std::size_t* header_size);

}  // namespace egomi::parquet::format
