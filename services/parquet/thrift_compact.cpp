// Thrift compact protocol encoder and bounded decoder (see thrift_compact.hpp).
#include "services/parquet/thrift_compact.hpp"

#include <limits>

#include "services/parquet/parquet_error.hpp"

namespace egomi::parquet::thrift {

uint64_t zigzag_encode(int64_t value) {
  return (static_cast<uint64_t>(value) << 1) ^ static_cast<uint64_t>(value >> 63);
}

int64_t zigzag_decode(uint64_t value) {
  return static_cast<int64_t>(value >> 1) ^ -static_cast<int64_t>(value & 1);
}

// ---- writer ------------------------------------------------------------------------------

void CompactWriter::varint(uint64_t value) {
  while (value >= 0x80) {
    out_->push_back(static_cast<uint8_t>(value | 0x80));
    value >>= 7;
  }
  out_->push_back(static_cast<uint8_t>(value));
}

void CompactWriter::field(int16_t id, CType type) {
  const int delta = id - last_id_;
  if (delta > 0 && delta <= 15) {
    out_->push_back(static_cast<uint8_t>((delta << 4) | static_cast<int>(type)));
  } else {
    out_->push_back(static_cast<uint8_t>(type));
    varint(zigzag_encode(id));
  }
  last_id_ = id;
}

void CompactWriter::field_i32(int16_t id, int32_t value) {
  field(id, CType::kI32);
  varint(zigzag_encode(value));
}

void CompactWriter::field_i64(int16_t id, int64_t value) {
  field(id, CType::kI64);
  varint(zigzag_encode(value));
}

void CompactWriter::field_bool(int16_t id, bool value) {
  field(id, value ? CType::kBoolTrue : CType::kBoolFalse);
}

void CompactWriter::field_binary(int16_t id, std::string_view bytes) {
  field(id, CType::kBinary);
  element_binary(bytes);
}

void CompactWriter::element_binary(std::string_view bytes) {
  varint(bytes.size());
  out_->insert(out_->end(), bytes.begin(), bytes.end());
}

void CompactWriter::field_struct(int16_t id) {
  field(id, CType::kStruct);
  begin_struct_element();
}

void CompactWriter::field_list(int16_t id, CType element_type, std::size_t size) {
  field(id, CType::kList);
  list_header(element_type, size);
}

void CompactWriter::list_header(CType element_type, std::size_t size) {
  if (size < 15) {
    out_->push_back(static_cast<uint8_t>((size << 4) | static_cast<std::size_t>(element_type)));
  } else {
    out_->push_back(static_cast<uint8_t>(0xF0 | static_cast<int>(element_type)));
    varint(size);
  }
}

void CompactWriter::begin_struct_element() {
  id_stack_.push_back(last_id_);
  last_id_ = 0;
}

void CompactWriter::end_struct() {
  out_->push_back(0);
  if (!id_stack_.empty()) {
    last_id_ = id_stack_.back();
    id_stack_.pop_back();
  } else {
    last_id_ = 0;
  }
}

// ---- reader ------------------------------------------------------------------------------

uint8_t CompactReader::read_byte() {
  if (pos_ >= bytes_.size()) {
    throw ParquetError("thrift: truncated data at byte " + std::to_string(pos_));
  }
  return bytes_[pos_++];
}

uint64_t CompactReader::read_varint() {
  uint64_t value = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    const uint8_t byte = read_byte();
    value |= static_cast<uint64_t>(byte & 0x7F) << shift;
    if ((byte & 0x80) == 0) {
      return value;
    }
  }
  throw ParquetError("thrift: varint longer than 10 bytes at byte " + std::to_string(pos_));
}

int32_t CompactReader::read_i32() {
  const int64_t value = zigzag_decode(read_varint());
  if (value < std::numeric_limits<int32_t>::min() || value > std::numeric_limits<int32_t>::max()) {
    throw ParquetError("thrift: i32 out of range at byte " + std::to_string(pos_));
  }
  return static_cast<int32_t>(value);
}

int64_t CompactReader::read_i64() { return zigzag_decode(read_varint()); }

std::string CompactReader::read_binary() {
  const uint64_t size = read_varint();
  if (size > bytes_.size() - pos_) {
    throw ParquetError("thrift: binary of " + std::to_string(size) + " bytes runs past the end");
  }
  std::string out(reinterpret_cast<const char*>(bytes_.data() + pos_), size);
  pos_ += size;
  return out;
}

bool CompactReader::read_bool_element() { return read_byte() == 1; }

CompactReader::Field CompactReader::read_field() {
  const uint8_t header = read_byte();
  Field f;
  const uint8_t type = header & 0x0F;
  if (type > static_cast<uint8_t>(CType::kStruct)) {
    throw ParquetError("thrift: unknown field type " + std::to_string(type));
  }
  f.type = static_cast<CType>(type);
  if (f.type == CType::kStop) {
    return f;
  }
  const int delta = header >> 4;
  if (delta != 0) {
    f.id = static_cast<int16_t>(last_id_ + delta);
  } else {
    const int64_t id = zigzag_decode(read_varint());
    if (id < std::numeric_limits<int16_t>::min() || id > std::numeric_limits<int16_t>::max()) {
      throw ParquetError("thrift: field id out of range");
    }
    f.id = static_cast<int16_t>(id);
  }
  last_id_ = f.id;
  f.bool_value = f.type == CType::kBoolTrue;
  return f;
}

void CompactReader::begin_struct() {
  if (id_stack_.size() >= static_cast<std::size_t>(kMaxDepth)) {
    throw ParquetError("thrift: structs nested deeper than " + std::to_string(kMaxDepth));
  }
  id_stack_.push_back(last_id_);
  last_id_ = 0;
}

void CompactReader::end_struct() {
  if (id_stack_.empty()) {
    last_id_ = 0;
    return;
  }
  last_id_ = id_stack_.back();
  id_stack_.pop_back();
}

CompactReader::ListHeader CompactReader::read_list_header() {
  const uint8_t header = read_byte();
  ListHeader h;
  const uint8_t type = header & 0x0F;
  if (type > static_cast<uint8_t>(CType::kStruct) || type == 0) {
    throw ParquetError("thrift: unknown list element type " + std::to_string(type));
  }
  h.element_type = static_cast<CType>(type);
  h.size = header >> 4;
  if (h.size == 15) {
    const uint64_t size = read_varint();
    // Every element takes at least one byte (bools and empty structs too).
    if (size > bytes_.size() - pos_) {
      throw ParquetError("thrift: list of " + std::to_string(size) + " elements runs past the end");
    }
    h.size = size;
  }
  return h;
}

void CompactReader::skip(CType type) { skip_depth(type, 0); }

void CompactReader::skip_element(CType type, int depth) {
  if (type == CType::kBoolTrue || type == CType::kBoolFalse) {
    read_byte();  // bool elements of lists and maps are one byte each
  } else {
    skip_depth(type, depth);
  }
}

void CompactReader::skip_depth(CType type, int depth) {
  if (depth > kMaxDepth) {
    throw ParquetError("thrift: values nested deeper than " + std::to_string(kMaxDepth));
  }
  switch (type) {
    case CType::kBoolTrue:
    case CType::kBoolFalse:
      return;  // a bool field's value is in its header
    case CType::kByte:
      read_byte();
      return;
    case CType::kI16:
    case CType::kI32:
    case CType::kI64:
      read_varint();
      return;
    case CType::kDouble:
      for (int i = 0; i < 8; ++i) {
        read_byte();
      }
      return;
    case CType::kBinary:
      read_binary();
      return;
    case CType::kList:
    case CType::kSet: {
      const ListHeader h = read_list_header();
      for (std::size_t i = 0; i < h.size; ++i) {
        skip_element(h.element_type, depth + 1);
      }
      return;
    }
    case CType::kMap: {
      const uint64_t size = read_varint();
      if (size == 0) {
        return;
      }
      if (size > bytes_.size() - pos_) {
        throw ParquetError("thrift: map runs past the end");
      }
      const uint8_t types = read_byte();
      const auto key = static_cast<CType>(types >> 4);
      const auto value = static_cast<CType>(types & 0x0F);
      for (uint64_t i = 0; i < size; ++i) {
        skip_element(key, depth + 1);
        skip_element(value, depth + 1);
      }
      return;
    }
    case CType::kStruct: {
      begin_struct();
      for (;;) {
        const Field f = read_field();
        if (f.type == CType::kStop) {
          break;
        }
        skip_depth(f.type, depth + 1);
      }
      end_struct();
      return;
    }
    case CType::kStop:
      break;
  }
  throw ParquetError("thrift: cannot skip a value of type " +
                     std::to_string(static_cast<int>(type)));
}

}  // namespace egomi::parquet::thrift
