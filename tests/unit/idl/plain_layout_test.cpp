// Every type that fastddsgen declares plain must have a C++ memory layout equal to its CDR
// layout: under data-sharing and zero-copy loans Fast DDS hands readers the serialised
// bytes as a T. fastddsgen 2.3 does not check padding, so this test does.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "services/dds/msg_traits.hpp"
#include "tests/support/message_type_list.hpp"

namespace egomi::testing {
namespace {

template <class T>
class PlainLayoutTest : public ::testing::Test {};

TYPED_TEST_SUITE(PlainLayoutTest, AllMessageTypes);

TYPED_TEST(PlainLayoutTest, PlainTypesReadBackFromTheirSerialisedBytes) {
  using T = TypeParam;
  typename dds::PubSubTypeOf<T>::type type;
  if (!type.is_plain()) GTEST_SKIP() << type.getName() << " is not plain (copied, never loaned)";
  const auto sample = std::make_unique<T>(make_sample<T>(3));
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(sample.get(), &payload));
  ASSERT_GE(payload.length, 4u);
  // What a zero-copy reader sees: the bytes after the encapsulation header, as a T.
  auto as_seen = std::make_unique<T>();
  const std::size_t n = std::min<std::size_t>(payload.length - 4, sizeof(T));
  std::memcpy(static_cast<void*>(as_seen.get()), payload.data + 4, n);
  EXPECT_TRUE(*as_seen == *sample) << type.getName()
                                   << ": C++ layout differs from CDR; order members by "
                                      "decreasing alignment";
}

}  // namespace
}  // namespace egomi::testing
