// MotorBank without a bus: routing by id, reply timing on the bus timeline (spacing and
// queueing at 1 Mbit/s), dropped replies, garbage frames, fault injection by id.
#include "services/dm/motor_bank.hpp"

#include <gtest/gtest.h>

#include "services/dm/motor_spec.hpp"
#include "tests/unit/dm/dm_test_frames.hpp"

namespace egomi::can::dm {
namespace {

using namespace egomi::can::dm::test;

const MotorLimits kDM4340 = model_limits(MotorModel::kDM4340);
const MotorLimits kDM4310 = model_limits(MotorModel::kDM4310);

BankOptions yam(BitTiming timing = BitTiming::kNominal) {
  BankOptions o;
  o.motors = preset_motor_list("yam");
  o.timing = timing;
  return o;
}

TEST(DmMotorBank, RepliesComeFromTheAddressedMotorOnItsMasterId) {
  MotorBank bank(yam());
  for (uint16_t id = 1; id <= 6; ++id) {
    const auto out = bank.handle(mit_frame(id, MitCommand{}, id <= 3 ? kDM4340 : kDM4310), kMs * id);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].frame.id, id + 0x10u);
    EXPECT_EQ(out[0].frame.len, 8);
    EXPECT_EQ(out[0].frame.data[0], id);  // disabled, id nibble
  }
  EXPECT_TRUE(bank.handle(mit_frame(9, MitCommand{}, kDM4310), 10 * kMs).empty());
  EXPECT_TRUE(bank.handle(mit_frame(0x11, MitCommand{}, kDM4310), 10 * kMs).empty());  // a feedback frame
  EXPECT_EQ(bank.counters().not_addressed, 2u);
  // A register request reaches only the motor named in D0-D1.
  const auto out = bank.handle(register_frame({3, RegisterOp::kRead, 23, 0}), 11 * kMs);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].frame.id, 0x13u);
  EXPECT_EQ(bits_float(decode_register(out[0].frame.payload())->raw), 28.0f);
}

TEST(DmMotorBank, ReplyIsDueAfterCommandAndReplyFrameTimes) {
  MotorBank bank(yam(BitTiming::kNominal));
  const int64_t t0 = 5 * kMs;
  const auto out = bank.handle(mit_frame(1, MitCommand{}, kDM4340), t0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].send_ns, t0 + 111 * kUs + 111 * kUs);
}

TEST(DmMotorBank, ExactTimingUsesTheFramesOwnBits) {
  MotorBank bank(yam(BitTiming::kExact));
  const int64_t t0 = 5 * kMs;
  const CanFrame command = mit_frame(1, MitCommand{0.0, 0.0, 10.0, 1.0, 0.0}, kDM4340);
  const auto out = bank.handle(command, t0);
  ASSERT_EQ(out.size(), 1u);
  const int64_t expected = t0 + frame_time_ns(command, 1'000'000, BitTiming::kExact) +
                           frame_time_ns(out[0].frame, 1'000'000, BitTiming::kExact);
  EXPECT_EQ(out[0].send_ns, expected);
  EXPECT_GE(out[0].send_ns - t0, 222 * kUs);
  EXPECT_LE(out[0].send_ns - t0, 270 * kUs);
}

TEST(DmMotorBank, RepliesQueueBehindEachOther) {
  // Six commands arriving at the same instant (a driver writing its whole chain at once):
  // the bus carries command, reply, command, reply, ... 111 µs each.
  MotorBank bank(yam(BitTiming::kNominal));
  const int64_t t0 = 10 * kMs;
  std::vector<int64_t> due;
  for (uint16_t id = 1; id <= 6; ++id) {
    const auto out = bank.handle(mit_frame(id, MitCommand{}, kDM4310), t0);
    ASSERT_EQ(out.size(), 1u);
    due.push_back(out[0].send_ns);
  }
  for (std::size_t k = 0; k < due.size(); ++k) {
    EXPECT_EQ(due[k], t0 + static_cast<int64_t>(2 * (k + 1)) * 111 * kUs) << k;
  }
  // A cycle of 6 motors takes 12 frames: 1.332 ms, i.e. at most ~750 Hz at 1 Mbit/s.
  EXPECT_EQ(bank.timeline().free_at_ns() - t0, 12 * 111 * kUs);
  // A command arriving after the bus went idle is not delayed.
  const auto later = bank.handle(mit_frame(1, MitCommand{}, kDM4310), t0 + 5 * kMs);
  EXPECT_EQ(later[0].send_ns, t0 + 5 * kMs + 222 * kUs);
}

TEST(DmMotorBank, ReplyLatencyIsAdded) {
  BankOptions o = yam(BitTiming::kNominal);
  o.reply_latency_s = 50e-6;
  MotorBank bank(o);
  const auto out = bank.handle(mit_frame(2, MitCommand{}, kDM4340), kMs);
  EXPECT_EQ(out[0].send_ns, kMs + 111 * kUs + 50 * kUs + 111 * kUs);
}

TEST(DmMotorBank, DropsTheNextNReplies) {
  MotorBank bank(yam());
  ASSERT_TRUE(bank.drop_next_replies(2, 2));
  EXPECT_FALSE(bank.drop_next_replies(9, 2));
  EXPECT_TRUE(bank.handle(mit_frame(2, MitCommand{}, kDM4340), 1 * kMs).empty());
  EXPECT_TRUE(bank.handle(mit_frame(2, MitCommand{}, kDM4340), 2 * kMs).empty());
  EXPECT_EQ(bank.handle(mit_frame(2, MitCommand{}, kDM4340), 3 * kMs).size(), 1u);
  EXPECT_EQ(bank.handle(mit_frame(1, MitCommand{}, kDM4340), 4 * kMs).size(), 1u);  // others unaffected
  EXPECT_EQ(bank.status(2)->replies_dropped, 2u);
  EXPECT_EQ(bank.status(2)->replies, 1u);
  EXPECT_EQ(bank.counters().replies_dropped, 2u);
}

TEST(DmMotorBank, DropsAFractionOfReplies) {
  MotorBank bank(yam());
  ASSERT_TRUE(bank.set_drop_rate(1, 0.25));
  int answered = 0;
  for (int i = 0; i < 4000; ++i) {
    answered += static_cast<int>(bank.handle(mit_frame(1, MitCommand{}, kDM4340), (i + 1) * kMs).size());
  }
  EXPECT_NEAR(answered, 3000, 150);  // seed 1, deterministic
  bank.clear_injections(5000 * kMs);
  EXPECT_EQ(bank.handle(mit_frame(1, MitCommand{}, kDM4340), 5001 * kMs).size(), 1u);
}

TEST(DmMotorBank, GarbageFramesCycleThroughTheirKinds) {
  MotorBank bank(yam(BitTiming::kNominal));
  const int64_t t0 = 3 * kMs;
  const auto out = bank.garbage(6, t0);
  ASSERT_EQ(out.size(), 6u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const CanFrame& f = out[i].frame;
    switch (i % 3) {
      case 0:
        EXPECT_GE(f.id, 0x11u);
        EXPECT_LE(f.id, 0x16u);
        EXPECT_EQ(f.len, 8);
        break;
      case 1:
        EXPECT_GE(f.id, 0x11u);
        EXPECT_LE(f.id, 0x16u);
        EXPECT_GE(f.len, 1);
        EXPECT_LE(f.len, 7);
        break;
      case 2:
        EXPECT_GE(f.id, 0x600u);
        EXPECT_LE(f.id, 0x6FFu);
        EXPECT_EQ(f.len, 8);
        break;
    }
    if (i > 0) {
      EXPECT_GT(out[i].send_ns, out[i - 1].send_ns);
    }
  }
  EXPECT_EQ(out[0].send_ns, t0 + 111 * kUs);
  EXPECT_EQ(bank.counters().garbage_frames, 6u);
}

TEST(DmMotorBank, InjectedFaultShowsInTheReply) {
  MotorBank bank(yam());
  bank.handle(special_frame(2, Special::kEnable), kMs);
  ASSERT_TRUE(bank.inject_fault(2, static_cast<uint8_t>(MotorState::kOverCurrent), 2 * kMs));
  EXPECT_FALSE(bank.inject_fault(42, 0xA, 2 * kMs));
  auto out = bank.handle(mit_frame(2, MitCommand{}, kDM4340), 3 * kMs);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].frame.data[0], 0xA2);
  EXPECT_EQ(bank.status(2)->state, 0xA);
  ASSERT_TRUE(bank.clear_error(2, 4 * kMs));
  out = bank.handle(mit_frame(2, MitCommand{}, kDM4340), 5 * kMs);
  EXPECT_EQ(out[0].frame.data[0], 0x02);
}

TEST(DmMotorBank, AdvanceRunsTimeoutsOfIdleMotors) {
  BankOptions o = yam();
  for (auto& m : o.motors) m.timeout_register = 100;  // 5 ms
  MotorBank bank(o);
  bank.handle(special_frame(4, Special::kEnable), kMs);
  bank.advance(5 * kMs);
  EXPECT_EQ(bank.status(4)->state, 0x1);
  bank.advance(7 * kMs);
  EXPECT_EQ(bank.status(4)->state, 0xD);
  EXPECT_EQ(bank.status(5)->state, 0x0);  // never enabled
}

}  // namespace
}  // namespace egomi::can::dm
