// Golden bytes of msgpack_numpy arrays and observations (generated with Debian's
// python3-msgpack + numpy using openpi_client.msgpack_numpy's pack_array rules), and one
// test per malformed response, each rejected with its own reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "policy_gateway/ndarray.hpp"
#include "policy_gateway/openpi_protocol.hpp"

namespace egomi::gateway {
namespace {

using Packer = msgpack::packer<msgpack::sbuffer>;

std::string hex(const msgpack::sbuffer& b) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto c = static_cast<unsigned char>(b.data()[i]);
    s += digits[c >> 4];
    s += digits[c & 15];
  }
  return s;
}

void pack_str(Packer& pk, std::string_view s) {
  pk.pack_str(static_cast<uint32_t>(s.size()));
  pk.pack_str_body(s.data(), static_cast<uint32_t>(s.size()));
}

TEST(NdArrayTest, Uint8GoldenBytes) {
  const uint8_t data[] = {1, 2, 3, 4};
  msgpack::sbuffer b;
  Packer pk(&b);
  pack_ndarray(pk, {DType::kUint8, {2, 2}, data, 4});
  EXPECT_EQ(hex(b), "84c40b5f5f6e6461727261795f5fc3c40464617461c40401020304c4056474797065a37c7531"
                    "c4057368617065920202");
}

TEST(NdArrayTest, Float32GoldenBytes) {
  const float data[] = {1.0F, -2.5F};
  msgpack::sbuffer b;
  Packer pk(&b);
  pack_ndarray(pk, {DType::kFloat32, {2}, reinterpret_cast<const uint8_t*>(data), 8});
  EXPECT_EQ(hex(b), "84c40b5f5f6e6461727261795f5fc3c40464617461c4080000803f000020c0c4056474797065"
                    "a33c6634c40573686170659102");
}

TEST(NdArrayTest, ObservationGoldenBytes) {
  const double state[] = {0.5};
  const uint8_t image[3] = {0, 0, 0};
  ObservationView obs;
  obs.state = {DType::kFloat64, {1}, reinterpret_cast<const uint8_t*>(state), 8};
  obs.images.push_back({"cam_high", {DType::kUint8, {1, 1, 3}, image, 3}});
  obs.prompt = "go";
  msgpack::sbuffer b;
  encode_observation(ObservationKeys{}, obs, b);
  EXPECT_EQ(hex(b),
            "83a5737461746584c40b5f5f6e6461727261795f5fc3c40464617461c408000000000000e03fc405647479"
            "7065a33c6638c40573686170659101a6696d6167657381a863616d5f6869676884c40b5f5f6e64617272"
            "61795f5fc3c40464617461c403000000c4056474797065a37c7531c405736861706593010103a670726f"
            "6d7074a2676f");
}

TEST(NdArrayTest, RoundTripParses) {
  const uint8_t data[] = {9, 8, 7, 6, 5, 4};
  msgpack::sbuffer b;
  Packer pk(&b);
  pack_ndarray(pk, {DType::kUint8, {3, 2}, data, 6});
  const auto h = msgpack::unpack(b.data(), b.size());
  NdArrayRef a;
  ASSERT_EQ(parse_ndarray(h.get(), a), NdArrayError::kNone);
  EXPECT_EQ(a.shape, (std::vector<int64_t>{3, 2}));
  EXPECT_EQ(std::memcmp(a.data, data, 6), 0);
}

// A response whose actions are H x D doubles of value `v`, encoded with `dtype`.
struct ResponseSpec {
  int rows = 40;
  int cols = 29;
  std::string dtype = "<f4";
  bool string_keys = false;
  double poison = 0.0;   // written at (3, 5) when non-zero
  bool with_timing = true;
};

std::string make_response(const ResponseSpec& spec) {
  const bool f8 = spec.dtype == "<f8";
  const std::size_t item = f8 ? 8 : 4;
  std::vector<uint8_t> data(static_cast<std::size_t>(spec.rows * spec.cols) * item);
  for (int i = 0; i < spec.rows * spec.cols; ++i) {
    double v = 0.01 * i;
    if (spec.poison != 0.0 && i == 3 * spec.cols + 5) v = spec.poison;
    if (f8) {
      std::memcpy(data.data() + 8 * static_cast<std::size_t>(i), &v, 8);
    } else {
      const float f = static_cast<float>(v);
      std::memcpy(data.data() + 4 * static_cast<std::size_t>(i), &f, 4);
    }
  }
  msgpack::sbuffer b;
  Packer pk(&b);
  pk.pack_map(spec.with_timing ? 2 : 1);
  pack_str(pk, "actions");
  pk.pack_map(4);
  const auto key = [&](std::string_view k) {
    if (spec.string_keys) {
      pack_str(pk, k);
    } else {
      pk.pack_bin(static_cast<uint32_t>(k.size()));
      pk.pack_bin_body(k.data(), static_cast<uint32_t>(k.size()));
    }
  };
  key("__ndarray__");
  pk.pack_true();
  key("data");
  pk.pack_bin(static_cast<uint32_t>(data.size()));
  pk.pack_bin_body(reinterpret_cast<const char*>(data.data()), static_cast<uint32_t>(data.size()));
  key("dtype");
  pack_str(pk, spec.dtype);
  key("shape");
  pk.pack_array(2);
  pk.pack(spec.rows);
  pk.pack(spec.cols);
  if (spec.with_timing) {
    pack_str(pk, "server_timing");
    pk.pack_map(1);
    pack_str(pk, "infer_ms");
    pk.pack(12.5);
  }
  return std::string(b.data(), b.size());
}

DecodedResponse decode(const std::string& bytes, int horizon = 40) {
  return decode_response(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), horizon, 29);
}

TEST(ResponseTest, AcceptsFloat32AndFloat64) {
  for (const std::string dtype : {"<f4", "<f8"}) {
    SCOPED_TRACE(dtype);
    ResponseSpec spec;
    spec.dtype = dtype;
    spec.rows = 50;
    const DecodedResponse r = decode(make_response(spec));
    ASSERT_EQ(r.error, ResponseError::kNone) << r.detail;
    EXPECT_EQ(r.actions.rows(), 50);
    EXPECT_EQ(r.actions.cols(), 29);
    EXPECT_NEAR(r.actions(2, 3), 0.01 * (2 * 29 + 3), 1e-6);
    ASSERT_TRUE(r.server_infer_ms.has_value());
    EXPECT_DOUBLE_EQ(*r.server_infer_ms, 12.5);
  }
}

TEST(ResponseTest, WrongShapeShortHorizon) {
  ResponseSpec spec;
  spec.rows = 39;
  const DecodedResponse r = decode(make_response(spec));
  EXPECT_EQ(r.error, ResponseError::kWrongShape);
  EXPECT_NE(r.detail.find("(39, 29)"), std::string::npos) << r.detail;
}

TEST(ResponseTest, WrongShapeWrongDim) {
  ResponseSpec spec;
  spec.cols = 32;
  EXPECT_EQ(decode(make_response(spec)).error, ResponseError::kWrongShape);
}

TEST(ResponseTest, NanAndInfRejected) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    ResponseSpec spec;
    spec.poison = bad;
    const DecodedResponse r = decode(make_response(spec));
    EXPECT_EQ(r.error, ResponseError::kNonFinite);
    EXPECT_NE(r.detail.find("step 3, index 5"), std::string::npos) << r.detail;
  }
}

TEST(ResponseTest, WrongDtypeRejected) {
  ResponseSpec spec;
  spec.dtype = "<i4";
  EXPECT_EQ(decode(make_response(spec)).error, ResponseError::kWrongDtype);
}

TEST(ResponseTest, StringKeysRejected) {
  ResponseSpec spec;
  spec.string_keys = true;
  EXPECT_EQ(decode(make_response(spec)).error, ResponseError::kStringKeys);
}

TEST(ResponseTest, EveryTruncationRejectedAsTruncated) {
  const std::string full = make_response(ResponseSpec{});
  for (std::size_t n = 1; n < full.size(); n += 97) {
    EXPECT_EQ(decode(full.substr(0, n)).error, ResponseError::kTruncated) << "length " << n;
  }
  EXPECT_EQ(decode(std::string()).error, ResponseError::kTruncated);
}

TEST(ResponseTest, DataSizeMismatchRejected) {
  std::string bytes = make_response(ResponseSpec{});
  // Claim 41 rows while the data holds 40: patch the shape array's first element.
  const std::size_t at = bytes.find(std::string("\x92\x28\x1d", 3));
  ASSERT_NE(at, std::string::npos);
  bytes[at + 1] = 0x29;
  EXPECT_EQ(decode(bytes).error, ResponseError::kDataSizeMismatch);
}

TEST(ResponseTest, OtherMalformedShapesEachHaveAReason) {
  msgpack::sbuffer b;
  Packer pk(&b);
  pk.pack_array(1);
  pk.pack(1);
  EXPECT_EQ(decode(std::string(b.data(), b.size())).error, ResponseError::kNotAMap);
  b.clear();
  pk.pack_map(1);
  pack_str(pk, "acts");
  pk.pack(1);
  EXPECT_EQ(decode(std::string(b.data(), b.size())).error, ResponseError::kMissingActions);
  b.clear();
  pk.pack_map(1);
  pack_str(pk, "actions");
  pk.pack_array(0);
  EXPECT_EQ(decode(std::string(b.data(), b.size())).error, ResponseError::kNotAnArray);
  EXPECT_EQ(decode(std::string("\xc1", 1)).error, ResponseError::kMalformed);
  EXPECT_EQ(decode(make_response(ResponseSpec{}) + "x").error, ResponseError::kMalformed);
}

TEST(ResponseTest, HostileLengthHeadersDoNotAllocate) {
  // An array header claiming 2^32-1 elements in a 5-byte frame.
  const std::string bytes("\xdd\xff\xff\xff\xff", 5);
  const DecodedResponse r = decode(bytes);
  EXPECT_NE(r.error, ResponseError::kNone);
}

TEST(ResponseTest, ReasonsAreDistinct) {
  std::set<std::string> names;
  for (const ResponseError e : all_response_errors()) names.insert(std::string(to_string(e)));
  EXPECT_EQ(names.size(), all_response_errors().size());
}

TEST(MetadataTest, JsonOfMetadata) {
  msgpack::sbuffer b;
  Packer pk(&b);
  pk.pack_map(1);
  pack_str(pk, "reset_pose");
  pk.pack_array(2);
  pk.pack(0.5);
  pk.pack(1);
  const auto json = msgpack_to_json(reinterpret_cast<const uint8_t*>(b.data()), b.size());
  ASSERT_TRUE(json.has_value());
  EXPECT_EQ(*json, "{\"reset_pose\": [0.5, 1]}");
}

}  // namespace
}  // namespace egomi::gateway
