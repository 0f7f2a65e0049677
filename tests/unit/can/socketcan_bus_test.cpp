// SocketCanBus. Two parts:
//  - can_socketcan_io: the raw I/O layer over an injected SOCK_SEQPACKET socketpair (runs
//    everywhere): struct can_frame / canfd_frame golden bytes both ways, flags, golden kernel
//    error frames, malformed records, deadlines.
//  - can_socketcan_vcan: two sockets on vcan0 (classic and FD exchange, kernel filters, the
//    error filter option, kernel timestamps, an error frame through vcan). This host's kernel
//    has no CAN (errno 97), so these skip here; the QEMU guest with vcan0 runs this binary
//    with EGOMI_REQUIRE_CAN=1, where a missing vcan0 is a failure.
#include "services/can/socketcan_bus.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "services/can/can_error.hpp"
#include "services/core/clock.hpp"

namespace egomi::can {
namespace {

constexpr int64_t kWaitNs = 2'000'000'000;

std::string hex(const uint8_t* bytes, std::size_t len) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < len; ++i) {
    out += digits[bytes[i] >> 4];
    out += digits[bytes[i] & 0xF];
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

// A bus on one end of a socketpair; the test plays the kernel on the other end.
struct InjectedBus {
  std::unique_ptr<SocketCanBus> bus;
  UniqueFd peer;
};

InjectedBus injected(bool fd) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds) != 0) {
    ADD_FAILURE() << "socketpair: " << std::strerror(errno);
    return {};
  }
  InjectedBus out;
  out.bus = std::make_unique<SocketCanBus>(UniqueFd(fds[0]), fd, "socketcan:injected");
  out.peer.reset(fds[1]);
  return out;
}

std::string read_peer(int fd) {
  uint8_t buf[128];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  return n < 0 ? std::string("read failed: ") + std::strerror(errno)
               : hex(buf, static_cast<std::size_t>(n));
}

void write_peer(int fd, std::string_view golden) {
  const std::vector<uint8_t> bytes = unhex(golden);
  ASSERT_EQ(::write(fd, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
}

// struct can_frame, 16 bytes: can_id (LE, flags in the top bits), len, pad, res0, len8_dlc,
// data[8]. struct canfd_frame, 72 bytes: can_id, len, flags, res0, res1, data[64].
constexpr const char* kClassic123 =
    "2301000002000000"
    "0102000000000000";
constexpr const char* kExtended =
    "45230181"
    "03000000"
    "aabbcc0000000000";  // 0x01012345|EFF
constexpr const char* kRemote7ff =
    "ff070040"
    "04000000"
    "0000000000000000";  // RTR, len 4
// Kernel error frame: CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_BUSOFF, data[1] = TX passive,
// data[6] = tx error counter 255 (as a driver's can_bus_off() + can_change_state() report).
constexpr const char* kErrorBusOffPassive =
    "44000020"
    "08000000"
    "002000000000ff00";

TEST(can_socketcan_io, SendsClassicAndExtendedRecords) {
  InjectedBus b = injected(false);
  ASSERT_TRUE(b.bus);
  CanFrame f;
  f.id = 0x123;
  f.len = 2;
  f.data[0] = 0x01;
  f.data[1] = 0x02;
  ASSERT_TRUE(b.bus->send(f)) << b.bus->last_error();
  EXPECT_EQ(read_peer(b.peer.get()), kClassic123);
  CanFrame e;
  e.id = 0x01012345;
  e.extended = true;
  e.len = 3;
  e.data[0] = 0xAA;
  e.data[1] = 0xBB;
  e.data[2] = 0xCC;
  ASSERT_TRUE(b.bus->send(e));
  EXPECT_EQ(read_peer(b.peer.get()), kExtended);
  CanFrame r;
  r.id = 0x7FF;
  r.remote = true;
  r.len = 4;
  ASSERT_TRUE(b.bus->send(r));
  EXPECT_EQ(read_peer(b.peer.get()), kRemote7ff);
  EXPECT_EQ(b.bus->counters().frames_sent.load(), 3u);
}

TEST(can_socketcan_io, SendsFdRecordsOnlyWhenEnabled) {
  InjectedBus classic = injected(false);
  CanFrame f;
  f.id = 0x010;
  f.fd = true;
  f.brs = true;
  f.len = 12;
  for (uint8_t i = 0; i < 12; ++i) f.data[i] = i;
  EXPECT_FALSE(classic.bus->send(f));
  EXPECT_NE(classic.bus->last_error().find("fd=true"), std::string::npos);
  InjectedBus fd = injected(true);
  ASSERT_TRUE(fd.bus->send(f)) << fd.bus->last_error();
  const std::string record = read_peer(fd.peer.get());
  ASSERT_EQ(record.size(), 2 * CANFD_MTU);
  EXPECT_EQ(record.substr(0, 40),
            "10000000"
            "0c010000"
            "000102030405060708090a0b");
}

TEST(can_socketcan_io, ReceivesRecords) {
  InjectedBus b = injected(true);
  write_peer(b.peer.get(), kClassic123);
  write_peer(b.peer.get(), kExtended);
  write_peer(b.peer.get(), kRemote7ff);
  std::string fd_record =
      "ab000000"
      "4003"
      "0000";  // id 0xAB, len 64, BRS|ESI
  for (int i = 0; i < 64; ++i) fd_record += "5a";
  write_peer(b.peer.get(), fd_record);
  CanFrame got;
  const int64_t before_ns = realtime_ns();
  ASSERT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_EQ(to_string(got), "0x123 [2] 01 02");
  EXPECT_GE(got.stamp_ns, before_ns);  // no SO_TIMESTAMPNS on a socketpair: receive time
  ASSERT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_EQ(to_string(got), "0x01012345 [3] aa bb cc");
  ASSERT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_EQ(to_string(got), "0x7ff [4] RTR");
  ASSERT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_TRUE(got.fd && got.brs && got.esi);
  EXPECT_EQ(got.len, 64);
  EXPECT_EQ(got.data[63], 0x5A);
}

TEST(can_socketcan_io, DecodesGoldenKernelErrorFrames) {
  InjectedBus b = injected(false);
  write_peer(b.peer.get(), kErrorBusOffPassive);
  write_peer(b.peer.get(),
             "02000020"
             "08000000"
             "0500000000000000");  // lost arbitration, bit 5
  write_peer(b.peer.get(),
             "28000020"
             "08000000"
             "0000041900000000");  // protocol stuff + no-ack
  CanFrame got;
  ASSERT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_TRUE(got.error);
  EXPECT_EQ(got.id, static_cast<uint32_t>(CAN_ERR_CRTL | CAN_ERR_BUSOFF));
  EXPECT_EQ(to_string(decode_error_frame(got)), "bus-off, error-passive");
  ASSERT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_EQ(to_string(decode_error_frame(got)), "lost-arbitration");
  ASSERT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_EQ(to_string(decode_error_frame(got)), "no-ack, protocol");
}

TEST(can_socketcan_io, MalformedRecordsAreSkipped) {
  InjectedBus b = injected(false);
  write_peer(b.peer.get(), "2301000002000000");  // 8 bytes: no CAN record
  write_peer(b.peer.get(),
             "2301000009000000"
             "0102030405060708");  // classic len 9
  write_peer(b.peer.get(), kClassic123);
  CanFrame got;
  ASSERT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x123u);
  EXPECT_EQ(b.bus->counters().malformed.load(), 2u);
}

TEST(can_socketcan_io, DeadlinesAndClosedPeer) {
  InjectedBus b = injected(false);
  CanFrame got;
  const int64_t start_ns = monotonic_ns();
  EXPECT_EQ(b.bus->receive(&got, start_ns + 100'000'000), RecvStatus::kTimeout);
  const int64_t waited_ns = monotonic_ns() - start_ns;
  EXPECT_GE(waited_ns, 100'000'000);
  EXPECT_LT(waited_ns, 1'000'000'000);
  EXPECT_EQ(b.bus->receive(&got, 0), RecvStatus::kTimeout);
  b.peer.reset();
  EXPECT_EQ(b.bus->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kError);
  EXPECT_EQ(b.bus->counters().receive_errors.load(), 1u);
  CanFrame f;
  f.id = 1;
  EXPECT_FALSE(b.bus->send(f));
  EXPECT_NE(b.bus->last_error().find("Broken pipe"), std::string::npos) << b.bus->last_error();
}

TEST(can_socketcan_io, KernelRefusalOfFiltersKeepsErrno) {
  InjectedBus b = injected(false);
  const std::array<CanFilter, 1> filters{CanFilter{0x10, 0x7FF, false}};
  EXPECT_FALSE(b.bus->set_filters(filters));
  EXPECT_NE(b.bus->last_error().find("CAN_RAW_FILTER"), std::string::npos);
  const std::string& error = b.bus->last_error();
  EXPECT_TRUE(error.find(std::strerror(EOPNOTSUPP)) != std::string::npos ||
              error.find(std::strerror(ENOPROTOOPT)) != std::string::npos)
      << error;
}

// ---- vcan0 -------------------------------------------------------------------------------

bool require_can() {
  const char* env = std::getenv("EGOMI_REQUIRE_CAN");
  return env != nullptr && std::string(env) == "1";
}

std::unique_ptr<SocketCanBus> open_vcan(bool fd, std::string* error) {
  try {
    return std::make_unique<SocketCanBus>("vcan0", fd);
  } catch (const BusOpenError& e) {
    *error = e.what();
    return nullptr;
  }
}

// Opens `var` on vcan0, or skips the test on a host without CAN (fails under
// EGOMI_REQUIRE_CAN=1).
#define OPEN_VCAN_OR_SKIP(var, fd)                                                   \
  std::string var##_error;                                                           \
  std::unique_ptr<SocketCanBus> var = open_vcan(fd, &var##_error);                   \
  if (!var) {                                                                        \
    if (require_can()) {                                                             \
      FAIL() << "EGOMI_REQUIRE_CAN=1 but vcan0 cannot be opened: " << var##_error;   \
    }                                                                                \
    GTEST_SKIP() << "SKIPPED: no SocketCAN vcan0 here (" << var##_error              \
                 << "); these tests run in the QEMU guest with EGOMI_REQUIRE_CAN=1"; \
  }

void drain(SocketCanBus& bus) {
  CanFrame f;
  while (bus.receive(&f, 0) == RecvStatus::kFrame) {
  }
}

TEST(can_socketcan_vcan, ClassicFramesBetweenTwoSockets) {
  OPEN_VCAN_OR_SKIP(a, false);
  OPEN_VCAN_OR_SKIP(b, false);
  drain(*b);
  const std::array<uint8_t, 8> bytes{0x01, 0x7F, 0xFF, 0x00, 0x10, 0x20, 0x30, 0x40};
  const int64_t before_ns = realtime_ns();
  ASSERT_TRUE(a->send(make_frame(0x011, bytes))) << a->last_error();
  CanFrame got;
  ASSERT_EQ(b->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame) << b->last_error();
  EXPECT_EQ(to_string(got), "0x011 [8] 01 7f ff 00 10 20 30 40");
  EXPECT_GE(got.stamp_ns, before_ns);  // the kernel's SO_TIMESTAMPNS stamp
  EXPECT_LE(got.stamp_ns, realtime_ns());
  CanFrame ext;
  ext.id = 0x1ABCDE0F;
  ext.extended = true;
  ext.len = 1;
  ext.data[0] = 0x42;
  ASSERT_TRUE(b->send(ext)) << b->last_error();
  ASSERT_EQ(a->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_EQ(to_string(got), "0x1abcde0f [1] 42");
  EXPECT_EQ(a->receive(&got, monotonic_ns() + 100'000'000), RecvStatus::kTimeout)
      << "a socket must not receive its own frames";
}

TEST(can_socketcan_vcan, FdFramesBetweenTwoSockets) {
  OPEN_VCAN_OR_SKIP(a, true);
  OPEN_VCAN_OR_SKIP(b, true);
  OPEN_VCAN_OR_SKIP(classic, false);
  drain(*b);
  CanFrame f;
  f.id = 0x123;
  f.fd = true;
  f.brs = true;
  f.len = 64;
  for (uint8_t i = 0; i < 64; ++i) f.data[i] = i;
  ASSERT_TRUE(a->send(f)) << a->last_error();
  CanFrame got;
  ASSERT_EQ(b->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_TRUE(got.fd);
  EXPECT_TRUE(got.brs);
  EXPECT_EQ(got.len, 64);
  EXPECT_EQ(got.data, f.data);
  ASSERT_TRUE(a->send(make_frame(0x001, {})));  // classic frames still pass on an FD socket
  ASSERT_EQ(b->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_FALSE(got.fd);
  // The classic socket sees the classic frame but never the FD one.
  ASSERT_EQ(classic->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_EQ(got.id, 0x001u);
  EXPECT_FALSE(got.fd);
  int on = 0;
  socklen_t len = sizeof on;
  ASSERT_EQ(::getsockopt(a->fd(), SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, &len), 0);
  EXPECT_EQ(on, 1);
}

TEST(can_socketcan_vcan, FiltersDropOtherIds) {
  OPEN_VCAN_OR_SKIP(a, false);
  OPEN_VCAN_OR_SKIP(b, false);
  const std::array<CanFilter, 2> filters{CanFilter{0x010, 0x7F0, false},
                                         CanFilter{0x1ABCDE00, 0x1FFFFF00, true}};
  ASSERT_TRUE(b->set_filters(filters)) << b->last_error();
  drain(*b);
  CanFrame ext;
  ext.id = 0x1ABCDE42;
  ext.extended = true;
  CanFrame ext_low;  // extended id whose low 11 bits match the standard filter
  ext_low.id = 0x00000015;
  ext_low.extended = true;
  ASSERT_TRUE(a->send(make_frame(0x020, {})));
  ASSERT_TRUE(a->send(make_frame(0x015, {})));
  ASSERT_TRUE(a->send(ext_low));
  ASSERT_TRUE(a->send(ext));
  ASSERT_TRUE(a->send(make_frame(0x7FF, {})));
  std::vector<std::string> seen;
  CanFrame got;
  while (b->receive(&got, monotonic_ns() + 300'000'000) == RecvStatus::kFrame) {
    seen.push_back(to_string(got));
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"0x015 [0]", "0x1abcde42 [0]"}));
  ASSERT_TRUE(b->set_filters({}));
  ASSERT_TRUE(a->send(make_frame(0x7FF, {})));
  EXPECT_EQ(b->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
}

TEST(can_socketcan_vcan, ErrorFilterIsSetAndErrorFramesArrive) {
  OPEN_VCAN_OR_SKIP(a, false);
  OPEN_VCAN_OR_SKIP(b, false);
  can_err_mask_t mask = 0;
  socklen_t len = sizeof mask;
  ASSERT_EQ(::getsockopt(b->fd(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, &len), 0)
      << std::strerror(errno);
  EXPECT_EQ(mask, kErrorMask);
  EXPECT_NE(mask & CAN_ERR_BUSOFF, 0u);
  EXPECT_NE(mask & CAN_ERR_CRTL, 0u);
  EXPECT_NE(mask & CAN_ERR_LOSTARB, 0u);
  int stamps = 0;
  len = sizeof stamps;
  ASSERT_EQ(::getsockopt(b->fd(), SOL_SOCKET, SO_TIMESTAMPNS, &stamps, &len), 0);
  EXPECT_EQ(stamps, 1);
  // vcan has no controller to report errors, but it loops a frame carrying CAN_ERR_FLAG back
  // to the sockets whose error mask matches, which is the path a real controller's error
  // frames take: it must arrive decoded, through the data filters.
  const std::array<CanFilter, 1> only_0x10{CanFilter{0x010, 0x7FF, false}};
  ASSERT_TRUE(b->set_filters(only_0x10));
  drain(*b);
  CanFrame error;
  error.error = true;
  error.id = CAN_ERR_CRTL | CAN_ERR_BUSOFF;
  error.len = CAN_ERR_DLC;
  error.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  ASSERT_TRUE(a->send(error)) << a->last_error();
  CanFrame got;
  ASSERT_EQ(b->receive(&got, monotonic_ns() + kWaitNs), RecvStatus::kFrame);
  EXPECT_TRUE(got.error);
  EXPECT_EQ(to_string(decode_error_frame(got)), "bus-off, error-passive");
}

TEST(can_socketcan_vcan, OpenErrorsNameTheInterface) {
  OPEN_VCAN_OR_SKIP(a, false);
  try {
    SocketCanBus missing("vcan9", false);
    ADD_FAILURE() << "vcan9 opened";
  } catch (const BusOpenError& e) {
    EXPECT_NE(std::string(e.what()).find("vcan9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such device"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace egomi::can
