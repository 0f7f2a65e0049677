// msgpack_numpy arrays: see ndarray.hpp for the wire layout.
#include "policy_gateway/ndarray.hpp"

#include <limits>

namespace egomi::gateway {
namespace {

constexpr std::string_view kNdarrayKey = "__ndarray__";
constexpr std::string_view kDataKey = "data";
constexpr std::string_view kDtypeKey = "dtype";
constexpr std::string_view kShapeKey = "shape";

void pack_bin_key(msgpack::packer<msgpack::sbuffer>& packer, std::string_view key) {
  packer.pack_bin(static_cast<uint32_t>(key.size()));
  packer.pack_bin_body(key.data(), static_cast<uint32_t>(key.size()));
}

std::string_view key_of(const msgpack::object& key) {
  if (key.type == msgpack::type::BIN) return {key.via.bin.ptr, key.via.bin.size};
  if (key.type == msgpack::type::STR) return {key.via.str.ptr, key.via.str.size};
  return {};
}

bool is_array_key(std::string_view key) {
  return key == kNdarrayKey || key == kDataKey || key == kDtypeKey || key == kShapeKey;
}

}  // namespace

std::string_view dtype_str(DType dtype) {
  switch (dtype) {
    case DType::kUint8: return "|u1";
    case DType::kFloat32: return "<f4";
    case DType::kFloat64: return "<f8";
  }
  return "?";
}

std::size_t dtype_size(DType dtype) {
  switch (dtype) {
    case DType::kUint8: return 1;
    case DType::kFloat32: return 4;
    case DType::kFloat64: return 8;
  }
  return 0;
}

std::string_view to_string(NdArrayError error) {
  switch (error) {
    case NdArrayError::kNone: return "none";
    case NdArrayError::kNotAMap: return "not_an_array";
    case NdArrayError::kStringKeys: return "string_keys";
    case NdArrayError::kMissingField: return "missing_array_field";
    case NdArrayError::kWrongDtype: return "wrong_dtype";
    case NdArrayError::kBadShape: return "bad_shape";
    case NdArrayError::kDataSizeMismatch: return "data_size_mismatch";
  }
  return "unknown";
}

void pack_ndarray(msgpack::packer<msgpack::sbuffer>& packer, const NdArrayView& array) {
  packer.pack_map(4);
  pack_bin_key(packer, kNdarrayKey);
  packer.pack_true();
  pack_bin_key(packer, kDataKey);
  packer.pack_bin(static_cast<uint32_t>(array.size_bytes));
  packer.pack_bin_body(reinterpret_cast<const char*>(array.data),
                       static_cast<uint32_t>(array.size_bytes));
  pack_bin_key(packer, kDtypeKey);
  const std::string_view dtype = dtype_str(array.dtype);
  packer.pack_str(static_cast<uint32_t>(dtype.size()));
  packer.pack_str_body(dtype.data(), static_cast<uint32_t>(dtype.size()));
  pack_bin_key(packer, kShapeKey);
  packer.pack_array(static_cast<uint32_t>(array.shape.size()));
  for (const int64_t n : array.shape) packer.pack(n);
}

NdArrayError parse_ndarray(const msgpack::object& object, NdArrayRef& out) {
  if (object.type != msgpack::type::MAP) return NdArrayError::kNotAMap;
  const msgpack::object* flag = nullptr;
  const msgpack::object* data = nullptr;
  const msgpack::object* dtype = nullptr;
  const msgpack::object* shape = nullptr;
  bool saw_string_key = false;
  for (uint32_t i = 0; i < object.via.map.size; ++i) {
    const msgpack::object_kv& kv = object.via.map.ptr[i];
    const std::string_view key = key_of(kv.key);
    if (kv.key.type == msgpack::type::STR) {
      if (is_array_key(key)) saw_string_key = true;
      continue;
    }
    if (kv.key.type != msgpack::type::BIN) continue;
    if (key == kNdarrayKey) flag = &kv.val;
    else if (key == kDataKey) data = &kv.val;
    else if (key == kDtypeKey) dtype = &kv.val;
    else if (key == kShapeKey) shape = &kv.val;
  }
  if (flag == nullptr && data == nullptr && dtype == nullptr && shape == nullptr) {
    return saw_string_key ? NdArrayError::kStringKeys : NdArrayError::kNotAMap;
  }
  if (flag == nullptr || data == nullptr || dtype == nullptr || shape == nullptr ||
      flag->type != msgpack::type::BOOLEAN || !flag->via.boolean) {
    return NdArrayError::kMissingField;
  }
  if (dtype->type != msgpack::type::STR) return NdArrayError::kWrongDtype;
  const std::string_view dt(dtype->via.str.ptr, dtype->via.str.size);
  if (dt == "|u1") out.dtype = DType::kUint8;
  else if (dt == "<f4") out.dtype = DType::kFloat32;
  else if (dt == "<f8") out.dtype = DType::kFloat64;
  else return NdArrayError::kWrongDtype;
  if (shape->type != msgpack::type::ARRAY || shape->via.array.size > 8) {
    return NdArrayError::kBadShape;
  }
  out.shape.clear();
  uint64_t count = 1;
  for (uint32_t i = 0; i < shape->via.array.size; ++i) {
    const msgpack::object& n = shape->via.array.ptr[i];
    if (n.type != msgpack::type::POSITIVE_INTEGER || n.via.u64 > (1ULL << 31)) {
      return NdArrayError::kBadShape;
    }
    count *= n.via.u64;
    if (count > (1ULL << 40)) return NdArrayError::kBadShape;
    out.shape.push_back(static_cast<int64_t>(n.via.u64));
  }
  if (data->type != msgpack::type::BIN ||
      static_cast<uint64_t>(data->via.bin.size) != count * dtype_size(out.dtype)) {
    return NdArrayError::kDataSizeMismatch;
  }
  out.data = reinterpret_cast<const uint8_t*>(data->via.bin.ptr);
  out.size_bytes = data->via.bin.size;
  return NdArrayError::kNone;
}

}  // namespace egomi::gateway
