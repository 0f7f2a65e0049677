// python-can udp_multicast wire format: our encoder against python-can's own bytes, and the
// decoder's acceptance and rejection rules (PROTOCOLS.md §9).
#include "services/can/udp_wire.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <random>
#include <string>
#include <vector>

namespace egomi::can::udp_wire {
namespace {

// Generated once by tests/unit/can/make_udp_goldens.py: python-can 4.1's pack_message()
// (Debian python3-can, /usr/bin/python3, msgpack 1.0.3) on the same four messages.
constexpr const char* kGoldenClassic =
    "8ba974696d657374616d70cb41d954fc40100000ae6172626974726174696f6e5f696411ae69735f657874656e"
    "6465645f6964c2af69735f72656d6f74655f6672616d65c2ae69735f6572726f725f6672616d65c2a76368616e"
    "6e656cc0a3646c6303a464617461c403017fffa569735f6664c2ae626974726174655f737769746368c2b56572"
    "726f725f73746174655f696e64696361746f72c2";
constexpr const char* kGoldenFdExtended =
    "8ba974696d657374616d70cb0000000000000000ae6172626974726174696f6e5f6964ce1abcde0fae69735f65"
    "7874656e6465645f6964c3af69735f72656d6f74655f6672616d65c2ae69735f6572726f725f6672616d65c2a7"
    "6368616e6e656cc0a3646c630ca464617461c40c000102030405060708090a0ba569735f6664c3ae6269747261"
    "74655f737769746368c3b56572726f725f73746174655f696e64696361746f72c2";
constexpr const char* kGoldenRemote =
    "8ba974696d657374616d70cb3ff8000000000000ae6172626974726174696f6e5f6964cd07ffae69735f657874"
    "656e6465645f6964c2af69735f72656d6f74655f6672616d65c3ae69735f6572726f725f6672616d65c2a76368"
    "616e6e656cc0a3646c6304a464617461c400a569735f6664c2ae626974726174655f737769746368c2b5657272"
    "6f725f73746174655f696e64696361746f72c2";
constexpr const char* kGoldenError =
    "8ba974696d657374616d70cb4000000000000000ae6172626974726174696f6e5f696444ae69735f657874656e"
    "6465645f6964c2af69735f72656d6f74655f6672616d65c2ae69735f6572726f725f6672616d65c3a76368616e"
    "6e656cc0a3646c6308a464617461c4080010000000000000a569735f6664c2ae626974726174655f7377697463"
    "68c2b56572726f725f73746174655f696e64696361746f72c2";

std::string hex(const std::vector<uint8_t>& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (uint8_t b : bytes) {
    out += digits[b >> 4];
    out += digits[b & 0xF];
  }
  return out;
}

std::vector<uint8_t> unhex(std::string_view text) {
  std::vector<uint8_t> out;
  for (std::size_t i = 0; i + 1 < text.size(); i += 2) {
    out.push_back(static_cast<uint8_t>(std::stoi(std::string(text.substr(i, 2)), nullptr, 16)));
  }
  return out;
}

CanFrame classic_frame() {
  CanFrame f;
  f.id = 0x011;
  f.len = 3;
  f.data[0] = 0x01;
  f.data[1] = 0x7F;
  f.data[2] = 0xFF;
  return f;
}

CanFrame fd_extended_frame() {
  CanFrame f;
  f.id = 0x1ABCDE0F;
  f.extended = true;
  f.fd = true;
  f.brs = true;
  f.len = 12;
  for (uint8_t i = 0; i < 12; ++i) f.data[i] = i;
  return f;
}

CanFrame remote_frame() {
  CanFrame f;
  f.id = 0x7FF;
  f.remote = true;
  f.len = 4;
  return f;
}

CanFrame error_frame() {
  CanFrame f;
  f.id = CAN_ERR_CRTL | CAN_ERR_BUSOFF;
  f.error = true;
  f.len = 8;
  f.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
  return f;
}

bool same_frame(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.extended == b.extended && a.fd == b.fd && a.brs == b.brs &&
         a.esi == b.esi && a.remote == b.remote && a.error == b.error && a.len == b.len &&
         a.data == b.data;
}

TEST(can_udp_wire, EncodesAsPythonCan) {
  EXPECT_EQ(hex(encode(classic_frame(), 1700000000.25)), kGoldenClassic);
  EXPECT_EQ(hex(encode(fd_extended_frame(), 0.0)), kGoldenFdExtended);
  EXPECT_EQ(hex(encode(remote_frame(), 1.5)), kGoldenRemote);
  EXPECT_EQ(hex(encode(error_frame(), 2.0)), kGoldenError);
}

TEST(can_udp_wire, DecodesPythonCanGoldens) {
  const std::pair<const char*, CanFrame> cases[] = {{kGoldenClassic, classic_frame()},
                                                    {kGoldenFdExtended, fd_extended_frame()},
                                                    {kGoldenRemote, remote_frame()},
                                                    {kGoldenError, error_frame()}};
  for (const auto& [golden, expected] : cases) {
    Decoded decoded;
    ASSERT_EQ(decode(unhex(golden), &decoded), DecodeError::kNone) << golden;
    EXPECT_TRUE(same_frame(decoded.frame, expected)) << to_string(decoded.frame);
  }
  Decoded classic;
  ASSERT_EQ(decode(unhex(kGoldenClassic), &classic), DecodeError::kNone);
  EXPECT_DOUBLE_EQ(classic.timestamp_s, 1700000000.25);
  Decoded zero;
  ASSERT_EQ(decode(unhex(kGoldenFdExtended), &zero), DecodeError::kNone);
  EXPECT_EQ(zero.timestamp_s, 0.0);
}

TEST(can_udp_wire, RoundTripsEveryValidLength) {
  for (bool fd : {false, true}) {
    for (std::size_t len = 0; len <= kFdMaxLen; ++len) {
      if (!valid_length(fd, len)) continue;
      CanFrame f;
      f.id = 0x123;
      f.fd = fd;
      f.len = static_cast<uint8_t>(len);
      for (std::size_t i = 0; i < len; ++i) f.data[i] = static_cast<uint8_t>(i * 7 + 1);
      Decoded d;
      ASSERT_EQ(decode(encode(f, 12.5), &d), DecodeError::kNone) << len;
      EXPECT_TRUE(same_frame(d.frame, f)) << to_string(d.frame);
    }
  }
}

// A hand-built msgpack map, for datagrams python-can would send with missing or odd keys.
struct MapBuilder {
  std::vector<uint8_t> body;
  uint8_t count = 0;
  void key(std::string_view k) {
    body.push_back(static_cast<uint8_t>(0xA0 | k.size()));
    body.insert(body.end(), k.begin(), k.end());
    ++count;
  }
  void uint(std::string_view k, uint8_t v) {  // positive fixint (< 128) or uint8
    key(k);
    if (v >= 0x80) body.push_back(0xCC);
    body.push_back(v);
  }
  void boolean(std::string_view k, bool v) {
    key(k);
    body.push_back(v ? 0xC3 : 0xC2);
  }
  void bin(std::string_view k, std::vector<uint8_t> v) {
    key(k);
    body.push_back(0xC4);
    body.push_back(static_cast<uint8_t>(v.size()));
    body.insert(body.end(), v.begin(), v.end());
  }
  void raw(std::string_view k, std::vector<uint8_t> v) {
    key(k);
    body.insert(body.end(), v.begin(), v.end());
  }
  std::vector<uint8_t> bytes() const {
    std::vector<uint8_t> out;
    out.reserve(body.size() + 1);
    out.push_back(static_cast<uint8_t>(0x80 | count));
    for (uint8_t b : body) out.push_back(b);
    return out;
  }
};

TEST(can_udp_wire, MissingKeysTakePythonCanDefaults) {
  MapBuilder m;
  m.uint("arbitration_id", 0x42);
  m.bin("data", {1, 2});
  Decoded d;
  ASSERT_EQ(decode(m.bytes(), &d), DecodeError::kNone);
  EXPECT_TRUE(d.frame.extended);  // python-can's default
  EXPECT_EQ(d.frame.len, 2);      // dlc = len(data)
  EXPECT_EQ(d.frame.id, 0x42u);
  EXPECT_EQ(d.timestamp_s, 0.0);
}

TEST(can_udp_wire, DataAsArrayAndUnknownKeysAccepted) {
  MapBuilder m;
  m.uint("arbitration_id", 0x10);
  m.boolean("is_extended_id", false);
  m.raw("data", {0x92, 0x05, 0xCC, 0xFE});  // [5, 254]
  m.uint("something_new", 1);
  Decoded d;
  ASSERT_EQ(decode(m.bytes(), &d), DecodeError::kNone);
  EXPECT_EQ(d.frame.len, 2);
  EXPECT_EQ(d.frame.data[1], 0xFE);
}

TEST(can_udp_wire, RejectsWrongDlc) {
  MapBuilder m;
  m.uint("arbitration_id", 0x10);
  m.boolean("is_extended_id", false);
  m.uint("dlc", 8);
  m.bin("data", {1, 2, 3});
  Decoded d;
  EXPECT_EQ(decode(m.bytes(), &d), DecodeError::kBadLength);
}

TEST(can_udp_wire, RejectsInvalidLengths) {
  MapBuilder classic9;
  classic9.boolean("is_extended_id", false);
  classic9.bin("data", std::vector<uint8_t>(9, 0));
  Decoded d;
  EXPECT_EQ(decode(classic9.bytes(), &d), DecodeError::kBadLength);
  MapBuilder fd10;
  fd10.boolean("is_fd", true);
  fd10.bin("data", std::vector<uint8_t>(10, 0));
  EXPECT_EQ(decode(fd10.bytes(), &d), DecodeError::kBadLength);
  MapBuilder fd65;
  fd65.boolean("is_fd", true);
  fd65.bin("data", std::vector<uint8_t>(65, 0));
  EXPECT_EQ(decode(fd65.bytes(), &d), DecodeError::kBadLength);
}

TEST(can_udp_wire, RejectsIdsOutOfRange) {
  MapBuilder standard;
  standard.boolean("is_extended_id", false);
  standard.raw("arbitration_id", {0xCD, 0x08, 0x00});  // 0x800
  Decoded d;
  EXPECT_EQ(decode(standard.bytes(), &d), DecodeError::kBadId);
  MapBuilder extended;
  extended.raw("arbitration_id", {0xCE, 0x20, 0x00, 0x00, 0x00});  // 2^29
  EXPECT_EQ(decode(extended.bytes(), &d), DecodeError::kBadId);
  MapBuilder negative;
  negative.raw("arbitration_id", {0xFF});  // -1
  EXPECT_EQ(decode(negative.bytes(), &d), DecodeError::kBadId);
}

TEST(can_udp_wire, RejectsContradictingFlags) {
  MapBuilder remote_fd;
  remote_fd.boolean("is_remote_frame", true);
  remote_fd.boolean("is_fd", true);
  Decoded d;
  EXPECT_EQ(decode(remote_fd.bytes(), &d), DecodeError::kBadFlags);
  MapBuilder brs_classic;
  brs_classic.boolean("bitrate_switch", true);
  EXPECT_EQ(decode(brs_classic.bytes(), &d), DecodeError::kBadFlags);
}

TEST(can_udp_wire, RejectsWrongTypes) {
  MapBuilder id_str;
  id_str.raw("arbitration_id", {0xA1, 'x'});
  Decoded d;
  EXPECT_EQ(decode(id_str.bytes(), &d), DecodeError::kBadType);
  MapBuilder data_str;
  data_str.raw("data", {0xA2, 'h', 'i'});
  EXPECT_EQ(decode(data_str.bytes(), &d), DecodeError::kBadType);
  MapBuilder flag_float;
  flag_float.raw("is_fd", {0xCA, 0, 0, 0, 0});
  EXPECT_EQ(decode(flag_float.bytes(), &d), DecodeError::kBadType);
}

TEST(can_udp_wire, RejectsNonMaps) {
  Decoded d;
  EXPECT_EQ(decode(std::vector<uint8_t>{}, &d), DecodeError::kNotMsgpack);
  EXPECT_EQ(decode(std::vector<uint8_t>{0xC1}, &d), DecodeError::kNotMsgpack);  // never used
  EXPECT_EQ(decode(std::vector<uint8_t>{0x93, 1, 2, 3}, &d), DecodeError::kNotMap);
  EXPECT_EQ(decode(std::vector<uint8_t>{0x81, 0x01, 0x02}, &d), DecodeError::kNotMap);
  std::vector<uint8_t> trailing = unhex(kGoldenClassic);
  trailing.push_back(0x00);
  EXPECT_EQ(decode(trailing, &d), DecodeError::kNotMsgpack);
  std::vector<uint8_t> cut = unhex(kGoldenClassic);
  cut.resize(cut.size() - 1);
  EXPECT_EQ(decode(cut, &d), DecodeError::kNotMsgpack);
  // Sizes that would make a naive parser allocate gigabytes.
  EXPECT_EQ(decode(std::vector<uint8_t>{0xDD, 0xFF, 0xFF, 0xFF, 0xFF}, &d),
            DecodeError::kNotMsgpack);
  EXPECT_EQ(decode(std::vector<uint8_t>{0xDF, 0xFF, 0xFF, 0xFF, 0xFF}, &d),
            DecodeError::kNotMsgpack);
  EXPECT_EQ(decode(std::vector<uint8_t>{0xC6, 0xFF, 0xFF, 0xFF, 0xFF}, &d),
            DecodeError::kNotMsgpack);
}

// Random mutations of valid datagrams never crash and never yield an invalid frame.
TEST(can_udp_wire, MutatedDatagramsAreRejectedOrValid) {
  const uint32_t seed = 20261213;
  std::mt19937 rng(seed);
  const std::vector<std::vector<uint8_t>> seeds = {unhex(kGoldenClassic), unhex(kGoldenFdExtended),
                                                   unhex(kGoldenRemote), unhex(kGoldenError)};
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> bytes = seeds[rng() % seeds.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng() % bytes.size();
      switch (rng() % 3) {
        case 0:
          bytes[pos] = static_cast<uint8_t>(rng());
          break;
        case 1:
          bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(pos));
          break;
        default:
          bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(pos),
                       static_cast<uint8_t>(rng()));
          break;
      }
      if (bytes.empty()) bytes.push_back(0);
    }
    Decoded d;
    if (decode(bytes, &d) == DecodeError::kNone) {
      ASSERT_TRUE(valid_length(d.frame.fd, d.frame.len)) << "seed " << seed << " case " << i;
      ASSERT_LE(d.frame.id, d.frame.extended ? kExtendedIdMask : kStandardIdMask)
          << "seed " << seed << " case " << i;
    }
  }
}

}  // namespace
}  // namespace egomi::can::udp_wire
