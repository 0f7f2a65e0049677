// Names of the schema enums, for error messages and the README's tables.
#include "services/parquet/schema.hpp"

namespace egomi::parquet {

std::string_view to_string(ColumnType type) {
  switch (type) {
    case ColumnType::kFloat32:
      return "float32";
    case ColumnType::kInt64:
      return "int64";
    case ColumnType::kFloat32List:
      return "float32 list";
    case ColumnType::kInt64List:
      return "int64 list";
  }
  return "unknown column type";
}

std::string_view to_string(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "none";
    case Compression::kZstd:
      return "zstd";
  }
  return "unknown compression";
}

}  // namespace egomi::parquet
