// The column model of egomi::parquet: the column types LeRobot v2.1 needs, the file
// compression, and how a column is laid out in Parquet (see README.md for the full subset).
//
//   kFloat32      required float <name>;                                   DuckDB FLOAT
//   kInt64        required int64 <name>;                                   DuckDB BIGINT
//   kFloat32List  required group <name> (LIST) {                           DuckDB FLOAT[]
//                   repeated group list { required float element; } }      Arrow list<float>
//                 every row holds exactly list_size values
//   kInt64List    required group <name> (LIST) {                           DuckDB BIGINT[]
//                   repeated group list { required int64 element; } }      Arrow list<int64>
//                 every row holds exactly list_size values
#pragma once

#include <string>
#include <string_view>

namespace egomi::parquet {

enum class ColumnType { kFloat32, kInt64, kFloat32List, kInt64List };

struct ColumnSpec {
  std::string name;  // any UTF-8 text except empty; dots are plain characters
  ColumnType type = ColumnType::kFloat32;
  int list_size = 0;  // values per row, >= 1, for the list types only (0 otherwise)

  bool operator==(const ColumnSpec&) const = default;
};

enum class Compression { kNone, kZstd };

// kFloat32List and kInt64List: a LIST column of list_size values per row.
constexpr bool is_list(ColumnType type) {
  return type == ColumnType::kFloat32List || type == ColumnType::kInt64List;
}
// kInt64 and kInt64List: INT64 values (ColumnData::ints); the others hold floats.
constexpr bool is_int64(ColumnType type) {
  return type == ColumnType::kInt64 || type == ColumnType::kInt64List;
}

std::string_view to_string(ColumnType type);
std::string_view to_string(Compression compression);

}  // namespace egomi::parquet
