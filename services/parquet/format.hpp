// Numeric constants of parquet-format's parquet.thrift that this library writes or checks
// (enum values and the field ids are those of the spec; do not renumber).
#pragma once

#include <cstdint>
#include <string_view>

namespace egomi::parquet::format {

inline constexpr std::string_view kMagic = "PAR1";

// enum Type
inline constexpr int32_t kTypeInt64 = 2;
inline constexpr int32_t kTypeFloat = 4;

// enum FieldRepetitionType
inline constexpr int32_t kRequired = 0;
inline constexpr int32_t kOptional = 1;
inline constexpr int32_t kRepeated = 2;

// enum ConvertedType
inline constexpr int32_t kConvertedList = 3;

// union LogicalType: field id of ListType
inline constexpr int16_t kLogicalList = 3;

// enum Encoding
inline constexpr int32_t kEncodingPlain = 0;
inline constexpr int32_t kEncodingRle = 3;

// enum CompressionCodec
inline constexpr int32_t kCodecUncompressed = 0;
inline constexpr int32_t kCodecZstd = 6;

// enum PageType
inline constexpr int32_t kPageData = 0;

// FileMetaData.version: 1 is what the spec recommends for maximum compatibility.
inline constexpr int32_t kFileVersion = 1;

}  // namespace egomi::parquet::format
