// Golden bytes of the Thrift compact protocol encoder (hand-computed from
// thrift-compact-protocol.md) and the bounded decoder's round trips and rejections.
#include "services/parquet/thrift_compact.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "services/parquet/file_metadata.hpp"
#include "services/parquet/parquet_error.hpp"

namespace egomi::parquet::thrift {
namespace {

using Bytes = std::vector<uint8_t>;

TEST(ThriftCompact, ZigzagMapsSignedToUnsigned) {
  EXPECT_EQ(zigzag_encode(0), 0u);
  EXPECT_EQ(zigzag_encode(-1), 1u);
  EXPECT_EQ(zigzag_encode(1), 2u);
  EXPECT_EQ(zigzag_encode(-2), 3u);
  EXPECT_EQ(zigzag_encode(2147483647), 4294967294u);
  EXPECT_EQ(zigzag_encode(-2147483648LL), 4294967295u);
  EXPECT_EQ(zigzag_encode(INT64_MIN), UINT64_MAX);
  for (int64_t v : {int64_t{0}, int64_t{-7}, int64_t{123456789}, INT64_MIN, INT64_MAX}) {
    EXPECT_EQ(zigzag_decode(zigzag_encode(v)), v);
  }
}

TEST(ThriftCompact, VarintIsLeb128) {
  auto enc = [](uint64_t v) {
    Bytes out;
    CompactWriter(&out).varint(v);
    return out;
  };
  EXPECT_EQ(enc(0), (Bytes{0x00}));
  EXPECT_EQ(enc(127), (Bytes{0x7F}));
  EXPECT_EQ(enc(128), (Bytes{0x80, 0x01}));
  EXPECT_EQ(enc(300), (Bytes{0xAC, 0x02}));
  EXPECT_EQ(enc(UINT64_MAX), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}));
}

TEST(ThriftCompact, FieldHeadersUseDeltaOrLongForm) {
  Bytes out;
  CompactWriter w(&out);
  w.field_i32(1, 5);        // delta 1, i32: 0x15, zigzag(5) = 10
  w.field_i64(3, -1);       // delta 2, i64: 0x26, zigzag(-1) = 1
  w.field_i32(20, 1);       // delta 17 > 15: type byte 0x05, zigzag(20) = 40, value 2
  w.field_i32(2, 0);        // negative delta: long form 0x05, zigzag(2) = 4, value 0
  w.field_bool(3, true);    // bool in the type nibble: 0x11
  w.field_bool(4, false);   // 0x12
  w.field_binary(5, "ab");  // 0x18, length 2, bytes
  w.end_struct();
  EXPECT_EQ(out, (Bytes{0x15, 0x0A, 0x26, 0x01, 0x05, 0x28, 0x02, 0x05, 0x04, 0x00, 0x11, 0x12,
                        0x18, 0x02, 'a', 'b', 0x00}));
}

TEST(ThriftCompact, ListsShortAndLongHeaders) {
  Bytes out;
  CompactWriter w(&out);
  w.field_list(2, CType::kI32, 3);  // field delta 2, list: 0x29; size 3 i32: 0x35
  w.element_i32(1);
  w.element_i32(2);
  w.element_i32(-3);
  EXPECT_EQ(out, (Bytes{0x29, 0x35, 0x02, 0x04, 0x05}));
  out.clear();
  w.list_header(CType::kBinary, 20);  // size >= 15: 0xF8, then varint 20
  EXPECT_EQ(out, (Bytes{0xF8, 0x14}));
  out.clear();
  w.list_header(CType::kStruct, 14);  // the largest short form
  EXPECT_EQ(out, (Bytes{0xEC}));
}

TEST(ThriftCompact, NestedStructRestoresTheFieldId) {
  Bytes out;
  CompactWriter w(&out);
  w.field_struct(3);  // 0x3C
  w.field_i32(1, 1);  // 0x15 0x02 (ids restart at 0 inside)
  w.end_struct();     // 0x00
  w.field_i32(4, 7);  // delta 1 from 3: 0x15 0x0E
  w.end_struct();
  EXPECT_EQ(out, (Bytes{0x3C, 0x15, 0x02, 0x00, 0x15, 0x0E, 0x00}));
}

TEST(ThriftCompact, PageHeaderGoldenBytes) {
  format::PageHeader h;
  h.type = 0;
  h.uncompressed_page_size = 100;
  h.compressed_page_size = 50;
  h.data_page_header = format::DataPageHeader{10, 0, 3, 3};
  Bytes out;
  format::encode_page_header(h, &out);
  EXPECT_EQ(out, (Bytes{0x15, 0x00, 0x15, 0xC8, 0x01, 0x15, 0x64, 0x2C, 0x15, 0x14, 0x15, 0x00,
                        0x15, 0x06, 0x15, 0x06, 0x00, 0x00}));
  std::size_t size = 0;
  const format::PageHeader back = format::decode_page_header(out, &size);
  EXPECT_EQ(size, out.size());
  EXPECT_EQ(back.uncompressed_page_size, 100);
  EXPECT_EQ(back.compressed_page_size, 50);
  ASSERT_TRUE(back.data_page_header);
  EXPECT_EQ(back.data_page_header->num_values, 10);
  EXPECT_EQ(back.data_page_header->definition_level_encoding, 3);
}

TEST(ThriftCompact, ReaderReadsWhatTheWriterWrote) {
  Bytes out;
  CompactWriter w(&out);
  w.field_i32(1, -123456);
  w.field_i64(2, INT64_MIN);
  w.field_binary(17, "observation.state");
  w.field_list(18, CType::kBinary, 2);
  w.element_binary("x");
  w.element_binary("");
  w.end_struct();

  CompactReader r(out);
  auto f = r.read_field();
  EXPECT_EQ(f.id, 1);
  EXPECT_EQ(f.type, CType::kI32);
  EXPECT_EQ(r.read_i32(), -123456);
  f = r.read_field();
  EXPECT_EQ(f.id, 2);
  EXPECT_EQ(r.read_i64(), INT64_MIN);
  f = r.read_field();
  EXPECT_EQ(f.id, 17);
  EXPECT_EQ(r.read_binary(), "observation.state");
  f = r.read_field();
  EXPECT_EQ(f.id, 18);
  const auto h = r.read_list_header();
  EXPECT_EQ(h.element_type, CType::kBinary);
  ASSERT_EQ(h.size, 2u);
  EXPECT_EQ(r.read_binary(), "x");
  EXPECT_EQ(r.read_binary(), "");
  EXPECT_EQ(r.read_field().type, CType::kStop);
  EXPECT_EQ(r.position(), out.size());
}

TEST(ThriftCompact, SkipsUnknownValuesOfEveryType) {
  // A struct holding a double, a byte, a list of bools, a map<i32,binary> and a nested
  // struct, followed by a field we then read.
  const Bytes bytes{0x1C,                                        // field 1: struct
                    0x17, 1,    2,    3,    4,    5,   6, 7, 8,  //   double
                    0x13, 0x7F,                                  //   byte
                    0x19, 0x11, 0x01,                            //   list<bool>[1]
                    0x1B, 0x01, 0x58, 0x02, 0x01, 'z',           //   map {1: "z"}
                    0x1C, 0x15, 0x02, 0x00,                      //   struct {i32}
                    0x00,                                        // end of field 1
                    0x15, 0x54,                                  // field 2: i32 42
                    0x00};
  CompactReader r(bytes);
  auto f = r.read_field();
  ASSERT_EQ(f.type, CType::kStruct);
  r.skip(f.type);
  f = r.read_field();
  EXPECT_EQ(f.id, 2);
  EXPECT_EQ(r.read_i32(), 42);
  EXPECT_EQ(r.read_field().type, CType::kStop);
}

TEST(ThriftCompact, RejectsTruncatedAndMalformedInput) {
  {
    const Bytes bytes{0x18, 0x05, 'a'};  // binary of 5 with 1 byte
    CompactReader r(bytes);
    r.read_field();
    EXPECT_THROW(r.read_binary(), ParquetError);
  }
  {
    const Bytes bytes(11, 0xFF);  // an 11-byte varint
    CompactReader r(bytes);
    EXPECT_THROW(r.read_varint(), ParquetError);
  }
  {
    const Bytes bytes{0x1D};  // type 13 does not exist
    CompactReader r(bytes);
    EXPECT_THROW(r.read_field(), ParquetError);
  }
  {
    const Bytes bytes{0x15, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F};  // i32 out of range
    CompactReader r(bytes);
    r.read_field();
    EXPECT_THROW(r.read_i32(), ParquetError);
  }
  {
    Bytes bytes;  // structs nested 100 deep
    for (int i = 0; i < 100; ++i) bytes.push_back(0x1C);
    CompactReader r(bytes);
    r.read_field();
    EXPECT_THROW(r.skip(CType::kStruct), ParquetError);
  }
  {
    const Bytes bytes{0x19, 0xF5, 0xFF, 0xFF, 0xFF, 0x0F};  // list claims 4G elements
    CompactReader r(bytes);
    r.read_field();
    EXPECT_THROW(r.skip(CType::kList), ParquetError);
  }
}

}  // namespace
}  // namespace egomi::parquet::thrift
