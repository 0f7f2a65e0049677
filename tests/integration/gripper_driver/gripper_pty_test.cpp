// The libmodbus driver against the simulated 2F-85 on a real pseudo-terminal: the bytes it
// puts on the wire are the manual's frames, activation takes the gripper's time, commands
// move the fingers, contact with an object is reported where the fingers stopped, the last
// command is held, calibration can be measured, and the poll rate respects the device.
#include <algorithm>
#include <vector>

#include "gripper_driver/modbus_rtu.hpp"
#include "tests/integration/gripper_driver/pty_fixture.hpp"

namespace egomi::gripper::testing {
namespace {

using GripperPty = PtyFixture;

TEST_F(GripperPty, ActivationPutsTheManualsFramesOnTheWire) {
  start();
  ASSERT_TRUE(activate());
  const auto frames = sim_->frames();
  ASSERT_GE(frames.size(), 4U);
  // A first full status read decides whether the gripper needs activating at all.
  EXPECT_EQ(to_hex(frames[0].bytes), "09 04 07 D0 00 03 B1 CE");
  EXPECT_EQ(to_hex(frames[1].bytes), "09 10 03 E8 00 03 06 00 00 00 00 00 00 73 30");  // reset
  EXPECT_EQ(to_hex(frames[2].bytes), "09 10 03 E8 00 03 06 01 00 00 00 00 00 72 E1");  // activate
  for (std::size_t i = 3; i < frames.size(); ++i) {
    EXPECT_EQ(to_hex(frames[i].bytes), "09 04 07 D0 00 01 30 0F") << "poll " << i;  // poll
  }
}

TEST_F(GripperPty, ActivationFlowTakesTheGrippersTimeThroughInactive) {
  SimulatorOptions sim;
  sim.model.activation_s = 0.3;
  start(sim);
  std::vector<msg::LifecycleState> states;
  const int64_t t0 = monotonic_ns();
  ASSERT_TRUE(step_until([&](const GripperReading& r) {
    if (states.empty() || states.back() != r.state) states.push_back(r.state);
    return r.state == msg::LIFECYCLE_ACTIVE;
  }, 5.0));
  EXPECT_GE(ns_to_s(monotonic_ns() - t0), 0.3);
  EXPECT_EQ(states, (std::vector<msg::LifecycleState>{msg::LIFECYCLE_CONFIGURED, msg::LIFECYCLE_INACTIVE,
                                                       msg::LIFECYCLE_ACTIVE}));
  EXPECT_TRUE(driver_->reading().status.activated());
  EXPECT_EQ(driver_->reading().fault_name, "");
}

TEST_F(GripperPty, AnAlreadyActivatedGripperIsNotSweptAgain) {
  start();
  ASSERT_TRUE(activate());
  DriverOptions again;
  again.serial.device = sim_->device_path();
  driver_ = std::make_unique<GripperDriver>(again, errors_);
  sim_->clear_frames();
  ASSERT_TRUE(activate());
  for (const auto& f : sim_->frames()) EXPECT_NE(f.bytes[1], kFcWriteMultiple) << to_hex(f.bytes);
}

TEST_F(GripperPty, CommandMovesTheFingersAndContactStopsThemAtTheObject) {
  SimulatorOptions sim;
  sim.model.object_raw = 120;
  start(sim);
  ASSERT_TRUE(activate());
  driver_->set_command({1.0F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.status.gOBJ == ObjectStatus::kContactClosing; }, 3.0));
  const GripperReading& r = driver_->reading();
  EXPECT_EQ(r.status.gPO, 120);
  EXPECT_EQ(r.status.gPR, 228);
  EXPECT_NEAR(r.closure, (120.0 - 3.0) / 225.0, 1e-6);
  EXPECT_GT(r.current_A, 0.0F);
  // The command went out as FC23 (write and read in one exchange) with the manual's bytes.
  const auto frames = sim_->frames();
  const auto write = std::find_if(frames.begin(), frames.end(), [](const ReceivedFrame& f) { return f.bytes[1] == kFcReadWrite; });
  ASSERT_NE(write, frames.end());
  const Registers cmd = CommandRegisters::go_to(228, 255, 128).to_registers();
  EXPECT_EQ(to_hex(write->bytes), to_hex(read_write_registers_request(9, kStatusAddress, 3, kCommandAddress, cmd)));
  driver_->set_command({0.0F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r2) {
    return r2.status.gOBJ == ObjectStatus::kAtPosition && r2.status.gPO == 3;
  }, 3.0));
  EXPECT_FLOAT_EQ(driver_->reading().closure, 0.0F);
}

TEST_F(GripperPty, WithoutNewCommandsTheLastOneIsHeldAndOnlyStatusIsPolled) {
  start();
  ASSERT_TRUE(activate());
  driver_->set_command({0.5F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.status.gOBJ == ObjectStatus::kAtPosition; }, 3.0));
  sim_->clear_frames();
  step_for(0.3);
  const auto frames = sim_->frames();
  ASSERT_GT(frames.size(), 20U);
  for (const auto& f : frames) EXPECT_EQ(to_hex(f.bytes), "09 04 07 D0 00 03 B1 CE");
  EXPECT_EQ(sim_->command(), CommandRegisters::go_to(116, 255, 128));
  EXPECT_EQ(driver_->reading().status.gPO, 116);
}

TEST_F(GripperPty, PollsAtAtLeast100HzAndNeverFasterThanTheDeviceAllows) {
  start();
  ASSERT_TRUE(activate());
  sim_->clear_frames();
  const uint64_t reads0 = driver_->reading().status_reads;
  step_for(1.0);
  const auto frames = sim_->frames();
  const uint64_t reads = driver_->reading().status_reads - reads0;
  EXPECT_GE(reads, 100U);
  EXPECT_LE(frames.size(), 200U);
  std::vector<double> gaps_ms;
  for (std::size_t i = 1; i < frames.size(); ++i) gaps_ms.push_back(1e-6 * static_cast<double>(frames[i].mono_ns - frames[i - 1].mono_ns));
  std::sort(gaps_ms.begin(), gaps_ms.end());
  ASSERT_FALSE(gaps_ms.empty());
  // Requests start at least 8 ms apart (125 Hz) by the driver's clock, never under the
  // device's 5 ms; at the simulator the median gap is the period (its arrival stamps carry
  // the scheduling jitter of a shared machine, so the minimum is checked at the source).
  EXPECT_GE(ns_to_s(driver_->reading().min_request_gap_ns), 0.008);
  EXPECT_NEAR(gaps_ms[gaps_ms.size() / 2], 8.0, 1.0);
}

TEST_F(GripperPty, CalibrationMeasuredAtActivation) {
  SimulatorOptions sim;
  sim.model.open_raw = 6;
  sim.model.closed_raw = 221;
  DriverOptions driver;
  driver.measure_calibration = true;
  start(sim, driver);
  ASSERT_TRUE(activate());
  EXPECT_EQ(driver_->reading().calibration.open_raw(), 6);
  EXPECT_EQ(driver_->reading().calibration.closed_raw(), 221);
  driver_->set_command({1.0F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.status.gOBJ == ObjectStatus::kAtPosition && r.status.gPR == 221; }, 3.0));
  EXPECT_FLOAT_EQ(driver_->reading().closure, 1.0F);
}

TEST_F(GripperPty, CalibrationWithAnObjectInTheWayIsAFault) {
  SimulatorOptions sim;
  sim.model.object_raw = 100;
  DriverOptions driver;
  driver.measure_calibration = true;
  start(sim, driver);
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.state == msg::LIFECYCLE_ERROR; }, 5.0));
  EXPECT_EQ(driver_->reading().fault_name, "calibration_blocked");
}

}  // namespace
}  // namespace egomi::gripper::testing
