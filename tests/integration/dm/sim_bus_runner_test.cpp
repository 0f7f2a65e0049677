// SimBusRunner in-process on a `udp:` bus of its own (group and port from a host-wide lease):
// the API the motor-chain tests use for fault injection, seen from a second endpoint on the
// bus. No DDS here.
#include "services/dm/sim_bus_runner.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"
#include "services/dm/motor_spec.hpp"
#include "tests/support/dds_harness.hpp"

namespace egomi::can::dm {
namespace {

using egomi::testing::DomainLease;
using egomi::testing::wait_until;

const MotorLimits kDM4340 = model_limits(MotorModel::kDM4340);

class DmSimBusRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    url_ = "udp:239.74.165." + std::to_string(lease_.id() % 250 + 1) + ":" + std::to_string(46000 + lease_.id());
    options_.bus_url = url_;
    options_.bank.motors = preset_motor_list("yam");
    bus_ = open_bus(url_);
  }

  void start() {
    sim_ = std::make_unique<SimBusRunner>(options_);
    sim_->start();
  }

  std::optional<CanFrame> wait_frame(const std::function<bool(const CanFrame&)>& accept, double timeout_s) {
    const int64_t deadline = monotonic_ns() + s_to_ns(timeout_s);
    CanFrame f;
    while (monotonic_ns() < deadline) {
      if (bus_->receive(&f, deadline) == RecvStatus::kFrame && accept(f)) return f;
    }
    return std::nullopt;
  }

  // Sends to motor `id` (DM4340 scaling is enough for the state nibble) and returns the
  // state of its reply, nullopt when none came within timeout_s.
  std::optional<uint8_t> exchange(uint32_t id, const Payload& p, double timeout_s = 1.0) {
    EXPECT_TRUE(bus_->send(make_frame(id, p))) << bus_->last_error();
    const auto f = wait_frame([id](const CanFrame& fr) { return fr.id == id + 0x10 && fr.len == 8; }, timeout_s);
    if (!f) return std::nullopt;
    return static_cast<uint8_t>(f->data[0] >> 4);
  }

  DomainLease lease_;
  std::string url_;
  SimRunnerOptions options_;
  std::unique_ptr<SimBusRunner> sim_;
  std::unique_ptr<CanBus> bus_;
};

TEST_F(DmSimBusRunnerTest, FaultInjectionApi) {
  start();
  EXPECT_EQ(sim_->bus_name(), url_);
  EXPECT_EQ(exchange(1, encode_special(Special::kEnable)), 0x1);
  ASSERT_TRUE(sim_->inject_fault(1, MotorState::kOverCurrent));
  EXPECT_FALSE(sim_->inject_fault(42, MotorState::kOverCurrent));
  EXPECT_EQ(exchange(1, encode_mit({}, kDM4340)), 0xA);
  ASSERT_TRUE(sim_->clear_error(1));
  EXPECT_EQ(exchange(1, encode_mit({}, kDM4340)), 0x0);

  ASSERT_TRUE(sim_->drop_next_replies(2, 1));
  EXPECT_EQ(exchange(2, encode_mit({}, kDM4340), 0.2), std::nullopt);
  EXPECT_EQ(exchange(2, encode_mit({}, kDM4340)), 0x0);

  ASSERT_TRUE(sim_->set_drop_rate(3, 1.0));
  EXPECT_EQ(exchange(3, encode_mit({}, kDM4340), 0.2), std::nullopt);
  sim_->clear_injections();
  EXPECT_EQ(exchange(3, encode_mit({}, kDM4340)), 0x0);

  sim_->emit_garbage(3);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(wait_frame([](const CanFrame&) { return true; }, 1.0).has_value()) << i;

  const auto s1 = sim_->status(1);
  ASSERT_TRUE(s1.has_value());
  EXPECT_EQ(s1->counters.frames, 3u);  // enable and two MIT frames
  EXPECT_EQ(sim_->status(2)->replies_dropped, 1u);
  EXPECT_EQ(sim_->bank_counters().garbage_frames, 3u);
  // The runner counts a frame after its send returns, so the last garbage frame can reach the
  // test before it is counted.
  EXPECT_TRUE(wait_until([&] { return sim_->counters().frames_sent == 5u + 3u; }, 2.0));
  const RunnerCounters c = sim_->counters();
  EXPECT_EQ(c.frames_received, 7u);
  EXPECT_EQ(c.frames_sent, 5u + 3u);  // 7 commands, 2 replies dropped, 3 garbage frames
  EXPECT_EQ(c.send_errors, 0u);
  EXPECT_EQ(c.loop_errors, 0u);
  sim_->stop();
  EXPECT_FALSE(sim_->running());
}

TEST_F(DmSimBusRunnerTest, TimeoutRegisterFiresWithoutTraffic) {
  for (auto& m : options_.bank.motors) m.timeout_register = 200;  // 10 ms
  start();
  EXPECT_EQ(exchange(4, encode_special(Special::kEnable)), 0x1);
  EXPECT_TRUE(wait_until([&] { return sim_->status(4)->state == 0xD; }, 2.0));
  EXPECT_TRUE(sim_->status(4)->damping);
  EXPECT_EQ(exchange(4, encode_mit({}, kDM4340)), 0xD);
}

TEST_F(DmSimBusRunnerTest, WithBankReachesTheModelAndRestartWorks) {
  start();
  sim_->with_bank([](MotorBank& bank, int64_t now_ns) {
    ASSERT_NE(bank.motor(5), nullptr);
    bank.inject_fault(5, static_cast<uint8_t>(MotorState::kOverload), now_ns);
  });
  EXPECT_EQ(exchange(5, encode_mit({}, kDM4340)), 0xE);
  sim_->stop();
  EXPECT_EQ(exchange(5, encode_mit({}, kDM4340), 0.1), std::nullopt);
  sim_->start();
  EXPECT_EQ(exchange(5, encode_mit({}, kDM4340)), 0xE);
}

TEST(DmSimBusRunnerUrl, BadUrlThrowsAtConstruction) {
  SimRunnerOptions o;
  o.bus_url = "tcp:nowhere";
  EXPECT_THROW(SimBusRunner sim(o), BusUrlError);
}

}  // namespace
}  // namespace egomi::can::dm
