// numpy arrays as openpi's msgpack_numpy puts them on the wire (PROTOCOLS.md §1): a msgpack
// map with four bin keys in this order,
//
// | key (bin)       | value                                   |
// |-----------------|-----------------------------------------|
// | `__ndarray__`   | true                                    |
// | `data`          | bin, C-order bytes, little endian       |
// | `dtype`         | str: "|u1", "<f4" or "<f8"              |
// | `shape`         | array of non-negative ints              |
//
// Pure encode/decode, no I/O, thread-safe. Decoding never throws: it returns a reason.
#pragma once

#include <msgpack.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace egomi::gateway {

enum class DType { kUint8, kFloat32, kFloat64 };

// "|u1", "<f4", "<f8".
std::string_view dtype_str(DType dtype);
std::size_t dtype_size(DType dtype);

// A borrowed array for encoding: `data` holds product(shape) * dtype_size bytes, C order.
struct NdArrayView {
  DType dtype = DType::kUint8;
  std::vector<int64_t> shape;
  const uint8_t* data = nullptr;
  std::size_t size_bytes = 0;
};

// A decoded array; `data` points into the msgpack zone it was decoded from (valid while the
// owning object_handle lives).
struct NdArrayRef {
  DType dtype = DType::kUint8;
  std::vector<int64_t> shape;
  const uint8_t* data = nullptr;
  std::size_t size_bytes = 0;
};

// Why a msgpack object is not an acceptable array. The strings (to_string) are the health
// counter reasons.
enum class NdArrayError {
  kNone,
  kNotAMap,          // the value is not a map at all
  kStringKeys,       // a map with "__ndarray__" etc. as str keys instead of bin
  kMissingField,     // a bin-keyed map lacking one of the four fields
  kWrongDtype,       // dtype not a string or not one of |u1, <f4, <f8
  kBadShape,         // shape not an array of non-negative ints
  kDataSizeMismatch  // data is not bin or its length != product(shape) * itemsize
};
std::string_view to_string(NdArrayError error);

void pack_ndarray(msgpack::packer<msgpack::sbuffer>& packer, const NdArrayView& array);

// Parses `object` as an array; on failure returns the reason and leaves `out` unspecified.
NdArrayError parse_ndarray(const msgpack::object& object, NdArrayRef& out);

}  // namespace egomi::gateway
