// The userspace bus between endpoints of one process on loopback: exchange, own datagrams
// dropped, filters, malformed datagrams counted and skipped, FD round trip, deadlines.
#include "services/can/udp_bus.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "services/can/unique_fd.hpp"
#include "services/core/clock.hpp"

namespace egomi::can {
namespace {

constexpr int64_t kWaitNs = 2'000'000'000;  // generous bound on every wait

// A group and port of this test process alone: the group's low bytes and the port come from
// the pid and a counter, so parallel test processes (and python-can's default) never meet.
UdpBusOptions unique_options(bool fd = false) {
  static int counter = 0;
  const int n = ::getpid() * 8 + counter++;
  UdpBusOptions o;
  o.group = "239.74." + std::to_string(170 + (n >> 16) % 80) + "." + std::to_string((n >> 8) % 256);
  o.port = static_cast<uint16_t>(20000 + n % 40000);
  o.fd = fd;
  return o;
}

CanFrame frame_with(uint32_t id, std::vector<uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

RecvStatus receive_within(UdpBus& bus, CanFrame* frame, int64_t wait_ns = kWaitNs) {
  return bus.receive(frame, monotonic_ns() + wait_ns);
}

// Sends raw bytes to the group from a plain socket, as a foreign or broken peer would.
void inject(const UdpBusOptions& o, const std::vector<uint8_t>& bytes) {
  UniqueFd s(::socket(AF_INET, SOCK_DGRAM, 0));
  ASSERT_TRUE(s.valid()) << std::strerror(errno);
  in_addr iface{};
  ::inet_pton(AF_INET, "127.0.0.1", &iface);
  ASSERT_EQ(::setsockopt(s.get(), IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface), 0);
  const int ttl = 0;
  ASSERT_EQ(::setsockopt(s.get(), IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl), 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(o.port);
  ::inet_pton(AF_INET, o.group.c_str(), &to.sin_addr);
  ASSERT_EQ(
      ::sendto(s.get(), bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
      static_cast<ssize_t>(bytes.size()))
      << std::strerror(errno);
}

TEST(can_udp_bus, TwoEndpointsExchangeFrames) {
  const UdpBusOptions o = unique_options();
  UdpBus a(o);
  UdpBus b(o);
  const int64_t before_ns = realtime_ns();
  ASSERT_TRUE(a.send(frame_with(0x011, {0x01, 0x7F, 0xFF}))) << a.last_error();
  CanFrame got;
  ASSERT_EQ(receive_within(b, &got), RecvStatus::kFrame) << b.last_error();
  EXPECT_EQ(got.id, 0x011u);
  EXPECT_FALSE(got.extended);
  EXPECT_EQ(got.len, 3);
  EXPECT_EQ(got.data[2], 0xFF);
  EXPECT_GE(got.stamp_ns, before_ns);
  EXPECT_LE(got.stamp_ns, realtime_ns());

  ASSERT_TRUE(b.send(frame_with(0x022, {0xAA}))) << b.last_error();
  ASSERT_EQ(receive_within(a, &got), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x022u);
  EXPECT_EQ(a.counters().frames_sent.load(), 1u);
  EXPECT_EQ(a.counters().frames_received.load(), 1u);
}

TEST(can_udp_bus, OwnDatagramsAreDropped) {
  const UdpBusOptions o = unique_options();
  UdpBus a(o);
  UdpBus b(o);
  ASSERT_TRUE(a.send(frame_with(0x011, {1})));
  CanFrame got;
  EXPECT_EQ(receive_within(a, &got, 200'000'000), RecvStatus::kTimeout);
  EXPECT_EQ(a.counters().own_dropped.load(), 1u);
  ASSERT_EQ(receive_within(b, &got), RecvStatus::kFrame);  // the other endpoint gets it
  EXPECT_EQ(b.counters().own_dropped.load(), 0u);
  EXPECT_EQ(ntohl(a.send_address().sin_addr.s_addr), INADDR_LOOPBACK);
  EXPECT_NE(a.send_address().sin_port, b.send_address().sin_port);
}

TEST(can_udp_bus, ThreeEndpointsEachDropOnlyTheirOwn) {
  const UdpBusOptions o = unique_options();
  UdpBus a(o);
  UdpBus b(o);
  UdpBus c(o);
  ASSERT_TRUE(a.send(frame_with(0x001, {1})));
  ASSERT_TRUE(b.send(frame_with(0x002, {2})));
  CanFrame got;
  ASSERT_EQ(receive_within(c, &got), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x001u);
  ASSERT_EQ(receive_within(c, &got), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x002u);
  ASSERT_EQ(receive_within(a, &got), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x002u);
  ASSERT_EQ(receive_within(b, &got), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x001u);
}

TEST(can_udp_bus, FiltersDropOtherIds) {
  const UdpBusOptions o = unique_options();
  UdpBus a(o);
  UdpBus b(o);
  const std::array<CanFilter, 2> filters{CanFilter{0x010, 0x7F0, false},  // 0x010..0x01F
                                         CanFilter{0x1ABCDE00, 0x1FFFFF00, true}};
  ASSERT_TRUE(b.set_filters(filters));
  CanFrame extended = frame_with(0x1ABCDE42, {7});
  extended.extended = true;
  CanFrame error;
  error.error = true;
  error.id = 0x40;  // bus-off: error frames are never filtered
  error.len = 8;
  ASSERT_TRUE(a.send(frame_with(0x020, {1})));
  ASSERT_TRUE(a.send(frame_with(0x015, {2})));
  ASSERT_TRUE(a.send(frame_with(0x01A, {3})));  // standard 0x01A passes the range filter
  ASSERT_TRUE(a.send(extended));
  CanFrame std_ext_id = frame_with(0x042, {4});  // standard id matching only the low bits
  ASSERT_TRUE(a.send(std_ext_id));
  ASSERT_TRUE(a.send(error));
  std::vector<uint32_t> ids;
  CanFrame got;
  while (receive_within(b, &got, 300'000'000) == RecvStatus::kFrame) ids.push_back(got.id);
  EXPECT_EQ(ids, (std::vector<uint32_t>{0x015, 0x01A, 0x1ABCDE42, 0x40}));
  EXPECT_EQ(b.counters().filtered.load(), 2u);
  ASSERT_TRUE(b.set_filters({}));
  ASSERT_TRUE(a.send(frame_with(0x020, {1})));
  EXPECT_EQ(receive_within(b, &got), RecvStatus::kFrame);
}

TEST(can_udp_bus, MalformedDatagramsAreCountedAndSkipped) {
  const UdpBusOptions o = unique_options();
  UdpBus a(o);
  UdpBus b(o);
  inject(o, {0xC1, 0xFF, 0x00});              // not msgpack
  inject(o, {0x93, 0x01, 0x02, 0x03});        // an array, not a map
  inject(o, {0xDD, 0xFF, 0xFF, 0xFF, 0xFF});  // an array of 4 G elements
  // A map python-can would also reject: dlc 8 with 3 data bytes.
  inject(o, {0x83, 0xAE, 'a', 'r', 'b', 'i',  't',  'r', 'a', 't', 'i', 'o',  'n',  '_', 'i', 'd',
             0x10, 0xA3, 'd', 'l', 'c', 0x08, 0xA4, 'd', 'a', 't', 'a', 0xC4, 0x03, 1,   2,   3});
  inject(o, std::vector<uint8_t>(udp_wire::kMaxDatagramBytes + 100, 0x80));  // too large
  ASSERT_TRUE(a.send(frame_with(0x033, {9})));
  CanFrame got;
  ASSERT_EQ(receive_within(b, &got), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x033u);
  EXPECT_EQ(b.counters().malformed.load(), 5u);
  EXPECT_EQ(b.rejects().not_msgpack.load(), 3u);
  EXPECT_EQ(b.rejects().bad_length.load(), 1u);
  EXPECT_EQ(b.rejects().truncated.load(), 1u);
  EXPECT_EQ(b.counters().frames_received.load(), 1u);
}

TEST(can_udp_bus, FdFramesRoundTrip) {
  const UdpBusOptions o = unique_options(true);
  UdpBus a(o);
  UdpBus b(o);
  CanFrame fd;
  fd.id = 0x1F0000AB;
  fd.extended = true;
  fd.fd = true;
  fd.brs = true;
  fd.esi = true;
  fd.len = 64;
  for (uint8_t i = 0; i < 64; ++i) fd.data[i] = static_cast<uint8_t>(0xFF - i);
  ASSERT_TRUE(a.send(fd)) << a.last_error();
  CanFrame got;
  ASSERT_EQ(receive_within(b, &got), RecvStatus::kFrame);
  EXPECT_TRUE(got.fd && got.brs && got.esi && got.extended);
  EXPECT_EQ(got.id, fd.id);
  EXPECT_EQ(got.len, 64);
  EXPECT_EQ(got.data, fd.data);
}

TEST(can_udp_bus, ClassicBusRefusesAndDropsFd) {
  const UdpBusOptions classic = unique_options(false);
  UdpBusOptions with_fd = classic;
  with_fd.fd = true;
  UdpBus a(classic);
  UdpBus fd_peer(with_fd);
  CanFrame fd;
  fd.id = 0x10;
  fd.fd = true;
  fd.len = 12;
  EXPECT_FALSE(a.send(fd));
  EXPECT_NE(a.last_error().find("fd=true"), std::string::npos) << a.last_error();
  EXPECT_EQ(a.counters().send_errors.load(), 1u);
  ASSERT_TRUE(fd_peer.send(fd));
  CanFrame got;
  EXPECT_EQ(receive_within(a, &got, 300'000'000), RecvStatus::kTimeout);
  EXPECT_EQ(a.rejects().fd_disabled.load(), 1u);
}

TEST(can_udp_bus, InvalidFramesAreNotSent) {
  UdpBus a(unique_options());
  CanFrame nine = frame_with(0x10, {});
  nine.len = 9;
  EXPECT_FALSE(a.send(nine));
  CanFrame big_id = frame_with(0x800, {});
  EXPECT_FALSE(a.send(big_id));
  EXPECT_NE(a.last_error().find("id out of range"), std::string::npos) << a.last_error();
  EXPECT_EQ(a.counters().send_errors.load(), 2u);
  EXPECT_EQ(a.counters().frames_sent.load(), 0u);
}

TEST(can_udp_bus, DeadlinesBoundTheWait) {
  UdpBus a(unique_options());
  CanFrame got;
  const int64_t start_ns = monotonic_ns();
  EXPECT_EQ(a.receive(&got, start_ns - 1), RecvStatus::kTimeout);  // past: polls once
  EXPECT_LT(monotonic_ns() - start_ns, 50'000'000);
  const int64_t wait_start_ns = monotonic_ns();
  EXPECT_EQ(a.receive(&got, wait_start_ns + 100'000'000), RecvStatus::kTimeout);
  const int64_t waited_ns = monotonic_ns() - wait_start_ns;
  EXPECT_GE(waited_ns, 100'000'000);
  EXPECT_LT(waited_ns, 1'000'000'000);
}

TEST(can_udp_bus, PastDeadlineStillDeliversAQueuedFrame) {
  const UdpBusOptions o = unique_options();
  UdpBus a(o);
  UdpBus b(o);
  ASSERT_TRUE(b.send(frame_with(0x001, {1})));  // b's own, dropped by b
  ASSERT_TRUE(a.send(frame_with(0x002, {2})));
  ::usleep(50'000);
  CanFrame got;
  ASSERT_EQ(b.receive(&got, 0), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x002u);
}

TEST(can_udp_bus, BadOptionsThrowOpenErrors) {
  UdpBusOptions unicast = unique_options();
  unicast.group = "10.1.2.3";
  EXPECT_THROW(UdpBus{unicast}, BusOpenError);
  UdpBusOptions any = unique_options();
  any.iface = "0.0.0.0";
  EXPECT_THROW(UdpBus{any}, BusOpenError);
  UdpBusOptions ttl = unique_options();
  ttl.ttl = 300;
  EXPECT_THROW(UdpBus{ttl}, BusOpenError);
}

}  // namespace
}  // namespace egomi::can
