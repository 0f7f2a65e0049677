// Faults over the pty: each gripper fault is reported with its name; a major one holds
// ERROR until an explicit re-activation (never an automatic one); a pulled device is
// reopened with backoff and the gripper resumes without being re-activated; replies with a
// bad CRC, from another slave, or missing are ignored and counted.
#include <algorithm>

#include "gripper_driver/modbus_rtu.hpp"
#include "tests/integration/gripper_driver/pty_fixture.hpp"

namespace egomi::gripper::testing {
namespace {

using GripperFault = PtyFixture;

bool wrote_activation_bit_zero(const std::vector<ReceivedFrame>& frames) {
  return std::any_of(frames.begin(), frames.end(), [](const ReceivedFrame& f) {
    return f.command && !f.command->rACT;
  });
}

class MajorFault : public PtyFixture, public ::testing::WithParamInterface<uint8_t> {};

TEST_P(MajorFault, HoldsErrorUntilExplicitReactivation) {
  const uint8_t code = GetParam();
  start();
  ASSERT_TRUE(activate());
  driver_->set_command({0.3F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.status.gOBJ == ObjectStatus::kAtPosition; }, 3.0));
  sim_->inject_fault(code);
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.state == msg::LIFECYCLE_ERROR; }, 1.0));
  EXPECT_EQ(driver_->reading().fault_name, fault_name(code));
  EXPECT_EQ(driver_->reading().status.gFLT, code);
  EXPECT_EQ(count_of(errors_, "major_fault"), 1U);
  EXPECT_EQ(count_of(errors_, "fault_" + std::string(fault_name(code))), 1U);
  // New commands are not applied and nothing re-activates on its own.
  sim_->clear_frames();
  driver_->set_command({0.9F, 1.0F, 0.5F});
  step_for(0.5);
  EXPECT_EQ(driver_->reading().state, msg::LIFECYCLE_ERROR);
  for (const auto& f : sim_->frames()) EXPECT_EQ(f.bytes[1], kFcReadInput) << to_hex(f.bytes);
  // The explicit re-activation: rACT 0 then 1, the activation poll, ACTIVE with no fault.
  driver_->request_reactivation();
  ASSERT_TRUE(activate());
  EXPECT_TRUE(wrote_activation_bit_zero(sim_->frames()));
  EXPECT_EQ(driver_->reading().fault_name, "");
  // The command from before the re-activation is not replayed.
  step_for(0.1);
  EXPECT_FALSE(sim_->command().rGTO);
}

INSTANTIATE_TEST_SUITE_P(EveryMajorCode, MajorFault,
                         ::testing::Values(kFaultUndervoltage, kFaultAutoReleaseInProgress, kFaultInternal,
                                           kFaultActivation, kFaultOvercurrent, kFaultAutoReleaseComplete));

TEST_F(GripperFault, MinorFaultIsReportedWhileCommandsStillApply) {
  start();
  ASSERT_TRUE(activate());
  sim_->inject_fault(kFaultOverTemperature);
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.fault_name == "over_temperature"; }, 1.0));
  EXPECT_EQ(driver_->reading().state, msg::LIFECYCLE_ACTIVE);
  driver_->set_command({1.0F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.status.gPO == 228; }, 3.0));
  sim_->clear_fault();
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.fault_name.empty(); }, 1.0));
}

TEST_F(GripperFault, ActivationTimeoutIsAnError) {
  SimulatorOptions sim;
  sim.model.activation_s = 10.0;
  DriverOptions driver;
  driver.activation_timeout_s = 0.3;
  start(sim, driver);
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.state == msg::LIFECYCLE_ERROR; }, 3.0));
  EXPECT_EQ(driver_->reading().fault_name, "activation_timeout");
}

TEST_F(GripperFault, UnpluggedDeviceIsReopenedWithBackoffAndResumesWithoutReactivation) {
  DriverOptions driver;
  driver.reconnect_min_s = 0.02;
  driver.reconnect_max_s = 0.16;
  start({}, driver);
  ASSERT_TRUE(activate());
  driver_->set_command({0.4F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.status.gOBJ == ObjectStatus::kAtPosition; }, 3.0));
  sim_->unplug();
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.fault_name == "device_lost"; }, 1.0));
  EXPECT_EQ(driver_->reading().state, msg::LIFECYCLE_ERROR);
  EXPECT_EQ(count_of(errors_, "device_lost"), 1U);
  step_for(1.0);
  // Backoff 0.02, 0.04, 0.08, then every 0.16 s: about 8 attempts in a second, not hundreds.
  const uint64_t attempts = count_of(errors_, "reopen_failed");
  EXPECT_GE(attempts, 4U);
  EXPECT_LE(attempts, 12U);
  EXPECT_EQ(driver_->reading().state, msg::LIFECYCLE_ERROR);
  sim_->clear_frames();
  sim_->replug();
  ASSERT_TRUE(activate());
  EXPECT_FALSE(wrote_activation_bit_zero(sim_->frames()));
  // The gripper itself saw a second without requests (minor fault 0x09) ...
  EXPECT_EQ(driver_->reading().fault_name, "no_communication");
  // ... which the held command, written again on the new connection, clears.
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.fault_name.empty(); }, 1.0));
  ASSERT_TRUE(step_until([&](const GripperReading&) {
    const auto f = sim_->frames();
    return std::any_of(f.begin(), f.end(), [](const ReceivedFrame& x) { return x.command.has_value(); });
  }, 1.0));
  EXPECT_EQ(sim_->command(), CommandRegisters::go_to(93, 255, 128));
}

TEST_F(GripperFault, BadCrcWrongSlaveAndSilentRepliesAreIgnoredAndCounted) {
  start();
  ASSERT_TRUE(activate());
  driver_->set_command({0.0F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.status.gOBJ == ObjectStatus::kAtPosition; }, 3.0));
  const uint64_t reads0 = driver_->reading().status_reads;
  sim_->corrupt_next_replies(3);
  step_for(0.15);
  sim_->wrong_slave_next_replies(2);
  step_for(0.15);
  sim_->silence_next_requests(2);
  step_for(0.2);
  EXPECT_EQ(count_of(errors_, "bad_crc"), 3U);
  EXPECT_EQ(count_of(errors_, "wrong_slave"), 2U);
  // Each silent frame is a timeout; on a loaded machine a late reply can add one more.
  EXPECT_EQ(sim_->counters().silent_requests, 2U);
  EXPECT_GE(count_of(errors_, "timeout"), 2U);
  EXPECT_LE(count_of(errors_, "timeout"), 4U);
  EXPECT_EQ(sim_->counters().corrupted_replies, 3U);
  EXPECT_EQ(sim_->counters().wrong_slave_replies, 2U);
  // None of them reached the state, which stayed valid and ACTIVE.
  EXPECT_EQ(driver_->reading().state, msg::LIFECYCLE_ACTIVE);
  EXPECT_EQ(driver_->reading().status.gPO, 3);
  EXPECT_GT(driver_->reading().status_reads, reads0 + 20);
}

TEST_F(GripperFault, AGripperThatStopsAnsweringIsAnErrorUntilItAnswersAgain) {
  start();
  ASSERT_TRUE(activate());
  sim_->silence_next_requests(1000);
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.fault_name == "no_response"; }, 2.0));
  EXPECT_EQ(driver_->reading().state, msg::LIFECYCLE_ERROR);
  sim_->silence_next_requests(0);
  ASSERT_TRUE(activate());
  EXPECT_EQ(driver_->reading().fault_name, "");
}

}  // namespace
}  // namespace egomi::gripper::testing
