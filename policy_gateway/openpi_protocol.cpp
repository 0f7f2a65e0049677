// openpi request/response encode and decode: see openpi_protocol.hpp.
#include "policy_gateway/openpi_protocol.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

namespace egomi::gateway {
namespace {

void pack_str(msgpack::packer<msgpack::sbuffer>& packer, std::string_view s) {
  packer.pack_str(static_cast<uint32_t>(s.size()));
  packer.pack_str_body(s.data(), static_cast<uint32_t>(s.size()));
}

const msgpack::object* find_str_key(const msgpack::object& map, std::string_view key) {
  if (map.type != msgpack::type::MAP) return nullptr;
  for (uint32_t i = 0; i < map.via.map.size; ++i) {
    const msgpack::object_kv& kv = map.via.map.ptr[i];
    if (kv.key.type == msgpack::type::STR &&
        std::string_view(kv.key.via.str.ptr, kv.key.via.str.size) == key) {
      return &kv.val;
    }
  }
  return nullptr;
}

std::optional<double> number_at(const msgpack::object& map, std::string_view outer,
                                std::string_view inner) {
  const msgpack::object* m = find_str_key(map, outer);
  if (m == nullptr) return std::nullopt;
  const msgpack::object* v = find_str_key(*m, inner);
  if (v == nullptr) return std::nullopt;
  switch (v->type) {
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64: return v->via.f64;
    case msgpack::type::POSITIVE_INTEGER: return static_cast<double>(v->via.u64);
    case msgpack::type::NEGATIVE_INTEGER: return static_cast<double>(v->via.i64);
    default: return std::nullopt;
  }
}

DecodedResponse fail(ResponseError error, std::string detail) {
  DecodedResponse r;
  r.error = error;
  r.detail = std::move(detail);
  return r;
}

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    s += (i ? ", " : "") + std::to_string(shape[i]);
  }
  return s + (shape.size() == 1 ? ",)" : ")");
}

void write_json(std::ostringstream& os, const msgpack::object& o, int depth) {
  if (depth > 16) {
    os << "\"...\"";
    return;
  }
  NdArrayRef array;
  if (o.type == msgpack::type::MAP && parse_ndarray(o, array) == NdArrayError::kNone) {
    os << "\"ndarray(" << dtype_str(array.dtype) << ", " << shape_text(array.shape) << ")\"";
    return;
  }
  switch (o.type) {
    case msgpack::type::MAP:
      os << '{';
      for (uint32_t i = 0; i < o.via.map.size; ++i) {
        if (i) os << ", ";
        const msgpack::object& k = o.via.map.ptr[i].key;
        if (k.type == msgpack::type::STR || k.type == msgpack::type::BIN) {
          os << msgpack::object(k);
        } else {
          os << '"' << msgpack::object(k) << '"';
        }
        os << ": ";
        write_json(os, o.via.map.ptr[i].val, depth + 1);
      }
      os << '}';
      break;
    case msgpack::type::ARRAY:
      os << '[';
      for (uint32_t i = 0; i < o.via.array.size; ++i) {
        if (i) os << ", ";
        write_json(os, o.via.array.ptr[i], depth + 1);
      }
      os << ']';
      break;
    default: os << o; break;
  }
}

}  // namespace

void encode_observation(const ObservationKeys& keys, const ObservationView& obs,
                        msgpack::sbuffer& out) {
  out.clear();
  msgpack::packer<msgpack::sbuffer> packer(&out);
  const bool nested = !keys.images_key.empty();
  const bool with_prompt = !keys.prompt_key.empty();
  const std::size_t entries =
      1 + (nested ? 1 : obs.images.size()) + (with_prompt ? 1 : 0);
  packer.pack_map(static_cast<uint32_t>(entries));
  pack_str(packer, keys.state_key);
  pack_ndarray(packer, obs.state);
  if (nested) {
    pack_str(packer, keys.images_key);
    packer.pack_map(static_cast<uint32_t>(obs.images.size()));
  }
  for (const auto& [name, image] : obs.images) {
    pack_str(packer, name);
    pack_ndarray(packer, image);
  }
  if (with_prompt) {
    pack_str(packer, keys.prompt_key);
    pack_str(packer, obs.prompt);
  }
}

std::string_view to_string(ResponseError error) {
  switch (error) {
    case ResponseError::kNone: return "none";
    case ResponseError::kTruncated: return "truncated_msgpack";
    case ResponseError::kMalformed: return "malformed_msgpack";
    case ResponseError::kNotAMap: return "response_not_a_map";
    case ResponseError::kMissingActions: return "missing_actions";
    case ResponseError::kStringKeys: return "string_keys";
    case ResponseError::kNotAnArray: return "actions_not_an_array";
    case ResponseError::kWrongDtype: return "wrong_dtype";
    case ResponseError::kWrongShape: return "wrong_shape";
    case ResponseError::kDataSizeMismatch: return "data_size_mismatch";
    case ResponseError::kNonFinite: return "non_finite";
  }
  return "unknown";
}

const std::vector<ResponseError>& all_response_errors() {
  static const std::vector<ResponseError> all = {
      ResponseError::kTruncated,  ResponseError::kMalformed,   ResponseError::kNotAMap,
      ResponseError::kMissingActions, ResponseError::kStringKeys, ResponseError::kNotAnArray,
      ResponseError::kWrongDtype, ResponseError::kWrongShape,  ResponseError::kDataSizeMismatch,
      ResponseError::kNonFinite};
  return all;
}

msgpack::unpack_limit network_unpack_limit(std::size_t frame_size) {
  // Every array element and map entry takes at least one byte of the frame.
  const std::size_t n = frame_size + 1;
  return msgpack::unpack_limit(n, n, n, n, n, 32);
}

DecodedResponse decode_response(const uint8_t* data, std::size_t size, int min_horizon,
                                int dim) {
  msgpack::object_handle handle;
  try {
    std::size_t offset = 0;
    handle = msgpack::unpack(reinterpret_cast<const char*>(data), size, offset, nullptr,
                             nullptr, network_unpack_limit(size));
    if (offset != size) {
      return fail(ResponseError::kMalformed, "trailing bytes after the msgpack object");
    }
  } catch (const msgpack::insufficient_bytes& e) {
    return fail(ResponseError::kTruncated, std::string("msgpack ended early: ") + e.what());
  } catch (const std::exception& e) {
    return fail(ResponseError::kMalformed, std::string("not msgpack: ") + e.what());
  }
  const msgpack::object& root = handle.get();
  if (root.type != msgpack::type::MAP) {
    return fail(ResponseError::kNotAMap, "top-level object is not a map");
  }
  const msgpack::object* actions = find_str_key(root, "actions");
  if (actions == nullptr) return fail(ResponseError::kMissingActions, "no \"actions\" key");
  NdArrayRef array;
  switch (parse_ndarray(*actions, array)) {
    case NdArrayError::kNone: break;
    case NdArrayError::kStringKeys:
      return fail(ResponseError::kStringKeys,
                  "\"actions\" uses str keys (\"__ndarray__\"), msgpack_numpy needs bin keys");
    case NdArrayError::kWrongDtype:
      return fail(ResponseError::kWrongDtype, "\"actions\" dtype is not |u1, <f4 or <f8");
    case NdArrayError::kBadShape:
      return fail(ResponseError::kWrongShape, "\"actions\" shape is not a list of ints");
    case NdArrayError::kDataSizeMismatch:
      return fail(ResponseError::kDataSizeMismatch,
                  "\"actions\" data length does not match shape and dtype");
    case NdArrayError::kNotAMap:
    case NdArrayError::kMissingField:
      return fail(ResponseError::kNotAnArray, "\"actions\" is not a numpy array map");
  }
  if (array.dtype == DType::kUint8) {
    return fail(ResponseError::kWrongDtype, "\"actions\" dtype |u1, need <f4 or <f8");
  }
  if (array.shape.size() != 2 || array.shape[0] < min_horizon || array.shape[1] != dim) {
    return fail(ResponseError::kWrongShape,
                "\"actions\" shape " + shape_text(array.shape) + ", need (H >= " +
                    std::to_string(min_horizon) + ", " + std::to_string(dim) + ")");
  }
  DecodedResponse r;
  r.dtype = array.dtype;
  const auto rows = static_cast<Eigen::Index>(array.shape[0]);
  const auto cols = static_cast<Eigen::Index>(array.shape[1]);
  r.actions.resize(rows, cols);
  double* dst = r.actions.data();
  const std::size_t n = static_cast<std::size_t>(rows * cols);
  if (array.dtype == DType::kFloat32) {
    for (std::size_t i = 0; i < n; ++i) {
      float f;
      std::memcpy(&f, array.data + 4 * i, 4);
      dst[i] = f;
    }
  } else {
    std::memcpy(dst, array.data, 8 * n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(dst[i])) {
      return fail(ResponseError::kNonFinite,
                  "non-finite action at step " + std::to_string(i / static_cast<std::size_t>(cols)) +
                      ", index " + std::to_string(i % static_cast<std::size_t>(cols)));
    }
  }
  r.policy_infer_ms = number_at(root, "policy_timing", "infer_ms");
  r.server_infer_ms = number_at(root, "server_timing", "infer_ms");
  return r;
}

std::optional<std::string> msgpack_to_json(const uint8_t* data, std::size_t size) {
  try {
    std::size_t offset = 0;
    const msgpack::object_handle handle =
        msgpack::unpack(reinterpret_cast<const char*>(data), size, offset, nullptr, nullptr,
                        network_unpack_limit(size));
    std::ostringstream os;
    write_json(os, handle.get(), 0);
    return os.str();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace egomi::gateway
