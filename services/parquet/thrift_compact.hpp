// Thrift compact protocol: the small encoder and decoder the Parquet footer and page headers
// need (no Thrift library). Spec: apache/thrift doc/specs/thrift-compact-protocol.md.
//
// Wire summary:
//   integers   i16/i32/i64 as zigzag ULEB128 varints; i8 as one byte
//   binary     ULEB128 length, then the bytes
//   field      short form (delta 1..15 from the previous id) << 4 | type, else type byte
//              then the id as a zigzag varint; bool fields carry their value in the type
//              (1 true, 2 false); a struct ends with a 0x00 stop byte
//   list       (size << 4) | element type when size < 15, else 0xF0 | type, ULEB128 size
//
// CompactWriter appends to a byte vector. CompactReader reads from a bounded span and throws
// ParquetError on truncation, overlong varints or unknown types; skip() skips any value,
// nested at most kMaxDepth deep, so unknown fields of newer writers are ignored safely.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace egomi::parquet::thrift {

// Compact protocol type ids.
enum class CType : uint8_t {
  kStop = 0,
  kBoolTrue = 1,
  kBoolFalse = 2,
  kByte = 3,
  kI16 = 4,
  kI32 = 5,
  kI64 = 6,
  kDouble = 7,
  kBinary = 8,
  kList = 9,
  kSet = 10,
  kMap = 11,
  kStruct = 12,
};

uint64_t zigzag_encode(int64_t value);
int64_t zigzag_decode(uint64_t value);

class CompactWriter {
 public:
  explicit CompactWriter(std::vector<uint8_t>* out) : out_(out) {}

  void varint(uint64_t value);
  // Field header for a non-bool field.
  void field(int16_t id, CType type);
  void field_i32(int16_t id, int32_t value);
  void field_i64(int16_t id, int64_t value);
  void field_bool(int16_t id, bool value);
  void field_binary(int16_t id, std::string_view bytes);
  // Opens a nested struct field; close it with end_struct().
  void field_struct(int16_t id);
  // Opens a list field; write `size` elements with the element_* calls.
  void field_list(int16_t id, CType element_type, std::size_t size);
  void list_header(CType element_type, std::size_t size);
  void element_i32(int32_t value) { varint(zigzag_encode(value)); }
  void element_binary(std::string_view bytes);
  // Starts a struct element of a list (no field header); close with end_struct().
  void begin_struct_element();
  // Writes the stop byte and restores the enclosing struct's field id.
  void end_struct();

 private:
  std::vector<uint8_t>* out_;
  int16_t last_id_ = 0;
  std::vector<int16_t> id_stack_;
};

class CompactReader {
 public:
  static constexpr int kMaxDepth = 32;

  struct Field {
    CType type = CType::kStop;
    int16_t id = 0;
    bool bool_value = false;  // for kBoolTrue / kBoolFalse
  };
  struct ListHeader {
    CType element_type = CType::kStop;
    std::size_t size = 0;
  };

  explicit CompactReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}

  // Reads the next field header of the current struct; type kStop ends it.
  Field read_field();
  void begin_struct();  // enter a nested struct (after its field header or as a list element)
  void end_struct();    // after read_field() returned kStop
  ListHeader read_list_header();
  uint64_t read_varint();
  int32_t read_i32();
  int64_t read_i64();
  std::string read_binary();
  // A bool list element (compact protocol writes 1 for true; 0 and 2 mean false).
  bool read_bool_element();
  // Skips one value of the given type (a field's value or a list element).
  void skip(CType type);

  std::size_t position() const { return pos_; }

 private:
  uint8_t read_byte();
  void skip_depth(CType type, int depth);
  void skip_element(CType type, int depth);

  std::span<const uint8_t> bytes_;
  std::size_t pos_ = 0;
  int16_t last_id_ = 0;
  std::vector<int16_t> id_stack_;
};

}  // namespace egomi::parquet::thrift
