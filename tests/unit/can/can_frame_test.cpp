// CanFrame helpers, userspace filters, error-frame decoding (goldens laid out as
// linux/can/error.h documents) and the move-only descriptor owner.
#include "services/can/can_frame.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <array>
#include <vector>

#include "services/can/can_error.hpp"
#include "services/can/can_filter.hpp"
#include "services/can/unique_fd.hpp"

namespace egomi::can {
namespace {

CanFrame error_frame(uint32_t classes, std::array<uint8_t, 8> data) {
  CanFrame frame;
  frame.error = true;
  frame.id = classes;
  frame.len = 8;
  for (std::size_t i = 0; i < 8; ++i) frame.data[i] = data[i];
  return frame;
}

TEST(can_frame, MakeFrameCopiesBytes) {
  const std::array<uint8_t, 3> bytes{0x01, 0x7F, 0xFF};
  const CanFrame frame = make_frame(0x011, bytes);
  EXPECT_EQ(frame.id, 0x011u);
  EXPECT_EQ(frame.len, 3);
  EXPECT_FALSE(frame.extended || frame.fd || frame.remote || frame.error);
  EXPECT_EQ(frame.payload().size(), 3u);
  EXPECT_EQ(frame.payload()[2], 0xFF);
  EXPECT_EQ(frame.stamp_ns, 0);
}

TEST(can_frame, MakeFrameAbortsOnNineBytes) {
  const std::vector<uint8_t> bytes(9, 0);
  EXPECT_DEATH(make_frame(0x001, bytes), "max 8");
  EXPECT_DEATH(make_frame(0x800, {}), "max 0x7ff");
}

TEST(can_frame, ValidLength) {
  for (std::size_t len = 0; len <= 8; ++len) {
    EXPECT_TRUE(valid_length(false, len)) << len;
    EXPECT_TRUE(valid_length(true, len)) << len;
  }
  EXPECT_FALSE(valid_length(false, 9));
  EXPECT_FALSE(valid_length(false, 64));
  for (std::size_t len : {12, 16, 20, 24, 32, 48, 64}) {
    EXPECT_TRUE(valid_length(true, len)) << len;
  }
  for (std::size_t len : {9, 10, 11, 13, 33, 63, 65, 255}) {
    EXPECT_FALSE(valid_length(true, len)) << len;
  }
}

TEST(can_frame, ToString) {
  const std::array<uint8_t, 8> bytes{0x01, 0x7F, 0xFF, 0, 0, 0, 0, 0x10};
  EXPECT_EQ(to_string(make_frame(0x011, bytes)), "0x011 [8] 01 7f ff 00 00 00 00 10");
  CanFrame ext;
  ext.id = 0x12345;
  ext.extended = true;
  ext.fd = true;
  ext.brs = true;
  ext.len = 1;
  ext.data[0] = 0xAB;
  EXPECT_EQ(to_string(ext), "0x00012345 [1] FD BRS ab");
  CanFrame remote;
  remote.id = 0x7FF;
  remote.remote = true;
  remote.len = 2;
  EXPECT_EQ(to_string(remote), "0x7ff [2] RTR");
  EXPECT_EQ(to_string(error_frame(CAN_ERR_BUSOFF, {})), "0x040 [8] ERR 00 00 00 00 00 00 00 00");
}

TEST(can_filter, MatchesIdMaskAndKind) {
  const CanFilter exact{0x011, kStandardIdMask, false};
  CanFrame frame = make_frame(0x011, {});
  EXPECT_TRUE(filter_matches(exact, frame));
  frame.id = 0x012;
  EXPECT_FALSE(filter_matches(exact, frame));
  const CanFilter range{0x010, 0x7F0, false};  // 0x010..0x01F
  EXPECT_TRUE(filter_matches(range, frame));
  frame.extended = true;  // same id, other kind
  EXPECT_FALSE(filter_matches(range, frame));
  const CanFilter ext{0x1ABCDE00, 0x1FFFFF00, true};
  frame.id = 0x1ABCDE42;
  EXPECT_TRUE(filter_matches(ext, frame));
}

TEST(can_filter, EmptyListAndErrorFramesPass) {
  const std::vector<CanFilter> none;
  const std::vector<CanFilter> only_0x20{{0x020, kStandardIdMask, false}};
  const CanFrame data = make_frame(0x011, {});
  EXPECT_TRUE(passes_filters(none, data));
  EXPECT_FALSE(passes_filters(only_0x20, data));
  EXPECT_TRUE(passes_filters(only_0x20, error_frame(CAN_ERR_BUSOFF, {})));
}

// Golden error frames, as drivers emit them (can_change_state, can_bus_off, ...).
TEST(can_error, BusOffGolden) {
  const CanErrorInfo info = decode_error_frame(error_frame(CAN_ERR_BUSOFF, {}));
  EXPECT_TRUE(info.bus_off);
  EXPECT_FALSE(info.controller);
  EXPECT_EQ(to_string(info), "bus-off");
}

TEST(can_error, ControllerPassiveAndWarningGolden) {
  // CAN_ERR_CRTL | CAN_ERR_CNT, data[1] = TX passive, data[6]/[7] = tx/rx error counters.
  const CanErrorInfo passive = decode_error_frame(
      error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 128, 0}));
  EXPECT_TRUE(passive.controller);
  EXPECT_TRUE(passive.error_passive);
  EXPECT_FALSE(passive.error_warning);
  EXPECT_EQ(to_string(passive), "error-passive");
  const CanErrorInfo warning = decode_error_frame(
      error_frame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_WARNING, 0, 0, 0, 0, 0, 96}));
  EXPECT_TRUE(warning.error_warning);
  EXPECT_FALSE(warning.error_passive);
  const CanErrorInfo overflow = decode_error_frame(
      error_frame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_OVERFLOW, 0, 0, 0, 0, 0, 0}));
  EXPECT_TRUE(overflow.rx_overflow);
  EXPECT_EQ(to_string(decode_error_frame(error_frame(CAN_ERR_CRTL, {}))), "controller");
}

TEST(can_error, EveryClassBit) {
  const CanErrorInfo info = decode_error_frame(
      error_frame(CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK |
                      CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED,
                  {3, 0, CAN_ERR_PROT_STUFF, CAN_ERR_PROT_LOC_ACK, 0, 0, 0, 0}));
  EXPECT_TRUE(info.tx_timeout && info.lost_arbitration && info.protocol && info.transceiver &&
              info.no_ack && info.bus_off && info.bus_error && info.restarted);
  EXPECT_FALSE(info.controller);
  EXPECT_EQ(to_string(info),
            "bus-off, lost-arbitration, no-ack, bus-error, protocol, transceiver, tx-timeout, "
            "restarted");
}

TEST(can_error, DataFrameDecodesToNothing) {
  CanFrame frame = make_frame(CAN_ERR_BUSOFF, {});
  const CanErrorInfo info = decode_error_frame(frame);
  EXPECT_FALSE(info.bus_off);
  EXPECT_EQ(to_string(info), "none");
}

bool is_open(int fd) { return ::fcntl(fd, F_GETFD) != -1; }

TEST(can_unique_fd, MoveEmptiesTheSource) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  ::close(pipe_fds[1]);
  UniqueFd a(pipe_fds[0]);
  UniqueFd b(std::move(a));
  EXPECT_EQ(a.get(), -1);  // NOLINT(bugprone-use-after-move): the point of the test
  EXPECT_FALSE(a.valid());
  EXPECT_EQ(b.get(), pipe_fds[0]);
  UniqueFd c;
  c = std::move(b);
  EXPECT_FALSE(b.valid());  // NOLINT(bugprone-use-after-move)
  EXPECT_TRUE(is_open(c.get()));
  { UniqueFd moved_from(std::move(c)); }
  EXPECT_FALSE(is_open(pipe_fds[0]));  // closed exactly once, by the last owner
}

TEST(can_unique_fd, ResetAndRelease) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  UniqueFd a(pipe_fds[0]);
  a.reset(pipe_fds[1]);
  EXPECT_FALSE(is_open(pipe_fds[0]));
  const int raw = a.release();
  EXPECT_FALSE(a.valid());
  EXPECT_TRUE(is_open(raw));
  ::close(raw);
}

}  // namespace
}  // namespace egomi::can
