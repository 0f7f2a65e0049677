// The libmodbus driver against the simulated 2F-85 on a real pseudo-terminal: the bytes it
// puts on the wire are the manual's frames, activation takes the gripper's time, commands
// move the fingers, contact with an object is reported where the fingers stopped, the last
// command is held, calibration can be measured, the poll schedule keeps the period and the
// device's minimum spacing, and an e-stop is the next request.
#include <algorithm>
#include <chrono>
#include <limits>
#include <thread>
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
  ASSERT_TRUE(step_cycles(30));
  const auto frames = sim_->frames();
  ASSERT_EQ(frames.size(), 30U);
  for (const auto& f : frames) EXPECT_EQ(to_hex(f.bytes), "09 04 07 D0 00 03 B1 CE");
  EXPECT_EQ(sim_->command(), CommandRegisters::go_to(116, 255, 128));
  EXPECT_EQ(driver_->reading().status.gPO, 116);
}

// At 125 Hz each request is scheduled one period after the start of the previous one (not
// after its end, which would fall under 100 Hz), and later only when the device's 5 ms after
// the end of the exchange requires it. Judged on the driver's own schedule and in cycles;
// wall time gets a loose sanity bound only, since a loaded host makes every cycle late.
TEST_F(GripperPty, PollsAtThePeriodAndNeverFasterThanTheDeviceAllows) {
  DriverOptions driver;
  driver.serial.response_timeout_s = 2.0;  // no timeout under load: every cycle reads the status
  start({}, driver);
  ASSERT_TRUE(activate());
  sim_->clear_frames();
  const int64_t period_ns = s_to_ns(1.0 / 125.0);
  const int64_t min_interval_ns = s_to_ns(DriverOptions{}.min_request_interval_s);
  const uint64_t n0 = driver_->reading().transactions;
  const uint64_t reads0 = driver_->reading().status_reads;
  const int64_t t0 = monotonic_ns();
  int checked = 0;
  while (driver_->reading().transactions < n0 + 125 && monotonic_ns() - t0 < s_to_ns(5.0)) {
    const uint64_t before = driver_->reading().transactions;
    driver_->step();
    const GripperReading& r = driver_->reading();
    if (r.transactions == before) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<int64_t>(0, driver_->next_due_mono_ns() - monotonic_ns())));
      continue;
    }
    ++checked;
    ASSERT_LE(r.last_request_start_ns, r.last_request_end_ns);
    EXPECT_EQ(driver_->next_due_mono_ns(),
              std::max(r.last_request_start_ns + period_ns, r.last_request_end_ns + min_interval_ns))
        << "cycle " << checked;
  }
  ASSERT_EQ(checked, 125) << "sanity bound: 125 cycles took more than 5 s";
  EXPECT_EQ(driver_->reading().status_reads - reads0, 125U) << "every cycle read the status";
  const auto frames = sim_->frames();
  ASSERT_EQ(frames.size(), 125U);
  for (const auto& f : frames) EXPECT_EQ(to_hex(f.bytes), "09 04 07 D0 00 03 B1 CE");
  // Never faster than the period by the driver's clock (a minimum: load cannot break it),
  // nor at the simulator in the median (its stamps carry this host's jitter both ways).
  EXPECT_GE(ns_to_s(driver_->reading().min_request_gap_ns), 0.008);
  std::vector<double> gaps_ms;
  for (std::size_t i = 1; i < frames.size(); ++i) gaps_ms.push_back(1e-6 * static_cast<double>(frames[i].mono_ns - frames[i - 1].mono_ns));
  std::sort(gaps_ms.begin(), gaps_ms.end());
  EXPECT_GE(gaps_ms[gaps_ms.size() / 2], 7.0);
}

// The device's 5 ms minimum runs from the end of one exchange to the start of the next. At
// 200 Hz a schedule counted from the start of each request (5 ms start to start) leaves only
// 5 ms minus the exchange (about 2.6 ms for FC04); the driver waits for the end. Checked at
// the simulator from stamps that cannot flatter the driver: the reply is stamped before it is
// written (the driver has it no earlier), the next request once it has arrived (the driver
// began it no later); so load can only widen the gap seen here, never narrow it.
TEST_F(GripperPty, NeverStartsARequestWithinTheDevicesMinimumOfTheEndOfThePrevious) {
  DriverOptions driver;
  driver.poll_rate_hz = 200.0;
  driver.serial.response_timeout_s = 2.0;  // no timeout under load: every reply ends its exchange
  start({}, driver);
  ASSERT_TRUE(activate());
  sim_->clear_frames();
  // Polls (FC04) and command exchanges (FC23, longer) both.
  for (int i = 0; i < 40; ++i) {
    driver_->set_command({(i % 2 == 0) ? 1.0F : 0.0F, 1.0F, 0.5F});
    ASSERT_TRUE(step_cycles(3));
  }
  const auto frames = sim_->frames();
  ASSERT_GE(frames.size(), 100U);
  int commands = 0;
  int64_t min_gap_ns = std::numeric_limits<int64_t>::max();
  for (std::size_t i = 1; i < frames.size(); ++i) {
    if (frames[i].command) ++commands;
    ASSERT_NE(frames[i - 1].reply_mono_ns, 0) << "request " << i - 1 << " got no reply";
    min_gap_ns = std::min(min_gap_ns, frames[i].mono_ns - frames[i - 1].reply_mono_ns);
  }
  EXPECT_GE(commands, 30);
  EXPECT_EQ(count_of(errors_, "timeout"), 0U);
  EXPECT_GE(min_gap_ns, s_to_ns(driver.min_request_interval_s))
      << "a request began " << 1e-6 * static_cast<double>(min_gap_ns) << " ms after the previous reply";
}

// An e-stop stops the fingers with the very next request (FC23 with rGTO = 0, the position
// kept), not after a poll; commands are refused while it is engaged, and after the release
// nothing is written until a new command arrives. Counted in bus requests, not milliseconds.
TEST_F(GripperPty, AnEStopIsTheNextRequestAndNothingMovesUntilANewCommand) {
  start();
  ASSERT_TRUE(activate());
  driver_->set_command({1.0F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([&](const GripperReading&) { return sim_->command().rGTO && sim_->command().rPR == 228; }, 2.0));
  // Right after an exchange: the next poll is not yet due.
  sim_->clear_frames();
  driver_->set_estop(true);
  ASSERT_TRUE(step_cycles(1));
  auto frames = sim_->frames();
  ASSERT_EQ(frames.size(), 1U);
  ASSERT_TRUE(frames[0].command.has_value()) << "the first request after the e-stop was " << to_hex(frames[0].bytes);
  EXPECT_FALSE(frames[0].command->rGTO);
  EXPECT_EQ(frames[0].command->rPR, 228) << "stopped where it was, not re-targeted";
  EXPECT_FALSE(driver_->set_command({0.0F, 1.0F, 0.5F})) << "a command during the e-stop was accepted";
  // Twenty more cycles engaged, then twenty released: only polls, the fingers stay stopped.
  for (const bool engaged : {true, false}) {
    driver_->set_estop(engaged);
    sim_->clear_frames();
    ASSERT_TRUE(step_cycles(20));
    frames = sim_->frames();
    for (const auto& f : frames) EXPECT_EQ(to_hex(f.bytes), "09 04 07 D0 00 03 B1 CE") << "engaged " << engaged;
    EXPECT_FALSE(sim_->command().rGTO);
  }
  ASSERT_TRUE(driver_->set_command({0.0F, 1.0F, 0.5F}));
  ASSERT_TRUE(step_cycles(1));
  EXPECT_TRUE(sim_->command().rGTO);
  EXPECT_EQ(sim_->command().rPR, 3);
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
