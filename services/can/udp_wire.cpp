// python-can udp_multicast msgpack encoding and decoding (udp_wire.hpp), on libmsgpack-cxx.
#include "services/can/udp_wire.hpp"

#include <cmath>
#include <cstring>
#include <exception>
#include <msgpack.hpp>
#include <string>

namespace egomi::can::udp_wire {

namespace {

// A growable byte buffer msgpack::packer writes into.
struct ByteBuffer {
  std::vector<uint8_t> bytes;
  void write(const char* data, std::size_t len) {
    const auto* p = reinterpret_cast<const uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + len);
  }
};

// Limits for the parser so that a hostile datagram cannot make it allocate much: a frame
// map has 11 entries and nothing nested but the data array some senders may use.
const msgpack::unpack_limit kLimits(/*array=*/kFdMaxLen, /*map=*/32, /*str=*/256,
                                    /*bin=*/kMaxDatagramBytes, /*ext=*/0, /*depth=*/3);

bool read_bool(const msgpack::object& o, bool* out) {
  if (o.type == msgpack::type::BOOLEAN) {
    *out = o.via.boolean;
    return true;
  }
  if (o.type == msgpack::type::POSITIVE_INTEGER && o.via.u64 <= 1) {
    *out = o.via.u64 == 1;
    return true;
  }
  return false;
}

}  // namespace

std::vector<uint8_t> encode(const CanFrame& frame, double timestamp_s) {
  ByteBuffer buffer;
  buffer.bytes.reserve(256);
  msgpack::packer<ByteBuffer> pk(buffer);
  const std::size_t data_len = frame.remote ? 0 : frame.len;
  pk.pack_map(11);
  pk.pack(std::string_view("timestamp"));
  // Always float 64 as Python's msgpack writes a float (msgpack-c would write an integral
  // value such as 2.0 as an integer).
  uint64_t bits = 0;
  std::memcpy(&bits, &timestamp_s, sizeof bits);
  buffer.bytes.push_back(0xCB);
  for (int shift = 56; shift >= 0; shift -= 8) {
    buffer.bytes.push_back(static_cast<uint8_t>(bits >> shift));
  }
  pk.pack(std::string_view("arbitration_id"));
  pk.pack_uint32(frame.id);
  pk.pack(std::string_view("is_extended_id"));
  pk.pack(frame.extended);
  pk.pack(std::string_view("is_remote_frame"));
  pk.pack(frame.remote);
  pk.pack(std::string_view("is_error_frame"));
  pk.pack(frame.error);
  pk.pack(std::string_view("channel"));
  pk.pack_nil();
  pk.pack(std::string_view("dlc"));
  pk.pack_uint32(frame.len);
  pk.pack(std::string_view("data"));
  pk.pack_bin(static_cast<uint32_t>(data_len));
  pk.pack_bin_body(reinterpret_cast<const char*>(frame.data.data()),
                   static_cast<uint32_t>(data_len));
  pk.pack(std::string_view("is_fd"));
  pk.pack(frame.fd);
  pk.pack(std::string_view("bitrate_switch"));
  pk.pack(frame.brs);
  pk.pack(std::string_view("error_state_indicator"));
  pk.pack(frame.esi);
  return std::move(buffer.bytes);
}

std::string_view to_string(DecodeError error) {
  switch (error) {
    case DecodeError::kNone:
      return "none";
    case DecodeError::kNotMsgpack:
      return "not one msgpack object";
    case DecodeError::kNotMap:
      return "not a map with string keys";
    case DecodeError::kBadType:
      return "a field has the wrong type";
    case DecodeError::kBadId:
      return "arbitration id out of range";
    case DecodeError::kBadLength:
      return "dlc does not match the data or is not a valid length";
    case DecodeError::kBadFlags:
      return "contradicting flags";
  }
  return "unknown";
}

DecodeError decode(std::span<const uint8_t> datagram, Decoded* out) {
  msgpack::object_handle handle;
  try {
    std::size_t offset = 0;
    handle = msgpack::unpack(reinterpret_cast<const char*>(datagram.data()), datagram.size(),
                             offset, nullptr, nullptr, kLimits);
    if (offset != datagram.size()) {
      return DecodeError::kNotMsgpack;
    }
  } catch (const std::exception&) {
    return DecodeError::kNotMsgpack;
  }
  const msgpack::object& root = handle.get();
  if (root.type != msgpack::type::MAP) {
    return DecodeError::kNotMap;
  }

  // python-can's Message defaults.
  double timestamp_s = 0.0;
  uint64_t id = 0;
  bool extended = true;
  bool remote = false;
  bool error = false;
  bool have_dlc = false;
  uint64_t dlc = 0;
  std::array<uint8_t, kFdMaxLen> data{};
  std::size_t data_len = 0;
  bool fd = false;
  bool brs = false;
  bool esi = false;

  const msgpack::object_map& map = root.via.map;
  for (uint32_t i = 0; i < map.size; ++i) {
    const msgpack::object& key_obj = map.ptr[i].key;
    const msgpack::object& value = map.ptr[i].val;
    if (key_obj.type != msgpack::type::STR) {
      return DecodeError::kNotMap;
    }
    const std::string_view key(key_obj.via.str.ptr, key_obj.via.str.size);
    if (key == "timestamp") {
      if (value.type == msgpack::type::FLOAT64 || value.type == msgpack::type::FLOAT32) {
        timestamp_s = value.via.f64;
      } else if (value.type == msgpack::type::POSITIVE_INTEGER) {
        timestamp_s = static_cast<double>(value.via.u64);
      } else if (value.type == msgpack::type::NEGATIVE_INTEGER) {
        timestamp_s = 0.0;
      } else {
        return DecodeError::kBadType;
      }
    } else if (key == "arbitration_id") {
      if (value.type == msgpack::type::NEGATIVE_INTEGER) {
        return DecodeError::kBadId;
      }
      if (value.type != msgpack::type::POSITIVE_INTEGER) {
        return DecodeError::kBadType;
      }
      id = value.via.u64;
    } else if (key == "is_extended_id") {
      if (!read_bool(value, &extended)) return DecodeError::kBadType;
    } else if (key == "is_remote_frame") {
      if (!read_bool(value, &remote)) return DecodeError::kBadType;
    } else if (key == "is_error_frame") {
      if (!read_bool(value, &error)) return DecodeError::kBadType;
    } else if (key == "is_fd") {
      if (!read_bool(value, &fd)) return DecodeError::kBadType;
    } else if (key == "bitrate_switch") {
      if (!read_bool(value, &brs)) return DecodeError::kBadType;
    } else if (key == "error_state_indicator") {
      if (!read_bool(value, &esi)) return DecodeError::kBadType;
    } else if (key == "dlc") {
      if (value.type == msgpack::type::NIL) {
        have_dlc = false;
      } else if (value.type == msgpack::type::POSITIVE_INTEGER) {
        have_dlc = true;
        dlc = value.via.u64;
      } else if (value.type == msgpack::type::NEGATIVE_INTEGER) {
        return DecodeError::kBadLength;
      } else {
        return DecodeError::kBadType;
      }
    } else if (key == "data") {
      if (value.type == msgpack::type::NIL) {
        data_len = 0;
      } else if (value.type == msgpack::type::BIN) {
        if (value.via.bin.size > kFdMaxLen) return DecodeError::kBadLength;
        data_len = value.via.bin.size;
        for (std::size_t b = 0; b < data_len; ++b) {
          data[b] = static_cast<uint8_t>(value.via.bin.ptr[b]);
        }
      } else if (value.type == msgpack::type::ARRAY) {
        if (value.via.array.size > kFdMaxLen) return DecodeError::kBadLength;
        data_len = value.via.array.size;
        for (std::size_t b = 0; b < data_len; ++b) {
          const msgpack::object& e = value.via.array.ptr[b];
          if (e.type != msgpack::type::POSITIVE_INTEGER || e.via.u64 > 0xFF) {
            return DecodeError::kBadType;
          }
          data[b] = static_cast<uint8_t>(e.via.u64);
        }
      } else {
        return DecodeError::kBadType;
      }
    }
    // channel and unknown keys: ignored.
  }

  if (remote) {
    data_len = 0;  // python-can drops the data of remote frames
    data.fill(0);
  }
  if (!have_dlc) {
    dlc = data_len;
  }
  if ((remote && (error || fd)) || (!fd && (brs || esi))) {
    return DecodeError::kBadFlags;
  }
  if (id > (extended ? uint64_t{kExtendedIdMask} : uint64_t{kStandardIdMask})) {
    return DecodeError::kBadId;
  }
  if (!valid_length(fd, dlc) || (!remote && dlc != data_len) || (remote && dlc > kClassicMaxLen)) {
    return DecodeError::kBadLength;
  }

  Decoded result;
  result.frame.id = static_cast<uint32_t>(id);
  result.frame.extended = extended;
  result.frame.remote = remote;
  result.frame.error = error;
  result.frame.fd = fd;
  result.frame.brs = brs;
  result.frame.esi = esi;
  result.frame.len = static_cast<uint8_t>(dlc);
  result.frame.data = data;
  result.timestamp_s = (std::isfinite(timestamp_s) && timestamp_s > 0.0) ? timestamp_s : 0.0;
  *out = result;
  return DecodeError::kNone;
}

}  // namespace egomi::can::udp_wire
