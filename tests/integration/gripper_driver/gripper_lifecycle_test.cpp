// Lifecycle corners over the pty, and the simulator checked against the manual from the
// driver's side of the line: the manual's request frames written raw to the pty get the
// manual's reply frames back, byte for byte.
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>

#include "gripper_driver/modbus_rtu.hpp"
#include "tests/integration/gripper_driver/pty_fixture.hpp"

namespace egomi::gripper::testing {
namespace {

using GripperLifecycle = PtyFixture;

// Writes `request` to the device and reads until `reply_length` bytes came or 1 s passed.
std::string exchange(int fd, const std::string& request_hex, std::size_t reply_length) {
  Bytes request;
  for (std::size_t i = 0; i + 2 <= request_hex.size(); i += 3) {
    request.push_back(static_cast<uint8_t>(std::stoi(request_hex.substr(i, 2), nullptr, 16)));
  }
  EXPECT_EQ(::write(fd, request.data(), request.size()), static_cast<ssize_t>(request.size()));
  Bytes reply;
  const int64_t end = monotonic_ns() + s_to_ns(1.0);
  while (reply.size() < reply_length && monotonic_ns() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    uint8_t buf[64];
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n > 0) reply.insert(reply.end(), buf, buf + n);
  }
  return to_hex(reply);
}

TEST_F(GripperLifecycle, SimulatorAnswersTheManualsFramesWithTheManualsReplies) {
  SimulatorOptions sim;
  sim.link_path = unique_link();
  sim.model.activation_s = 0.3;
  GripperSimulator s(sim);
  const int fd = ::open(s.device_path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  termios tio{};
  ASSERT_EQ(tcgetattr(fd, &tio), 0);
  cfmakeraw(&tio);
  ASSERT_EQ(tcsetattr(fd, TCSANOW, &tio), 0);
  EXPECT_EQ(exchange(fd, "09 10 03 E8 00 03 06 00 00 00 00 00 00 73 30", 8), "09 10 03 E8 00 03 01 30");
  EXPECT_EQ(exchange(fd, "09 10 03 E8 00 03 06 01 00 00 00 00 00 72 E1", 8), "09 10 03 E8 00 03 01 30");
  EXPECT_EQ(exchange(fd, "09 04 07 D0 00 01 30 0F", 7), "09 04 02 11 00 54 A1");  // activating
  // Activated after 0.3 s: polled, not waited for blindly.
  std::string reply;
  const int64_t end = monotonic_ns() + s_to_ns(2.0);
  while (monotonic_ns() < end && (reply = exchange(fd, "09 04 07 D0 00 01 30 0F", 7)) != "09 04 02 31 00 4D 61") {
    EXPECT_EQ(reply, "09 04 02 11 00 54 A1");
  }
  EXPECT_EQ(reply, "09 04 02 31 00 4D 61");
  ::close(fd);
}

TEST_F(GripperLifecycle, WithoutActivateOnStartItWaitsInactiveForAnExplicitActivation) {
  DriverOptions driver;
  driver.activate_on_start = false;
  start({}, driver);
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.state == msg::LIFECYCLE_INACTIVE; }, 2.0));
  EXPECT_EQ(driver_->reading().fault_name, "not_activated");
  step_for(0.2);
  const auto frames = sim_->frames();
  EXPECT_TRUE(std::none_of(frames.begin(), frames.end(), [](const ReceivedFrame& f) { return f.command.has_value(); }));
  driver_->request_reactivation();
  ASSERT_TRUE(activate());
}

TEST_F(GripperLifecycle, AMissingDeviceIsUnconfiguredUntilItAppears) {
  DriverOptions driver;
  driver.reconnect_min_s = 0.02;
  driver.reconnect_max_s = 0.05;
  driver.serial.device = unique_link();
  driver_ = std::make_unique<GripperDriver>(driver, errors_);
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.fault_name == "device_not_found"; }, 1.0));
  EXPECT_EQ(driver_->reading().state, msg::LIFECYCLE_UNCONFIGURED);
  EXPECT_GE(count_of(errors_, "open_failed"), 1U);
  SimulatorOptions sim;
  sim.link_path = driver.serial.device;
  sim.model.activation_s = 0.2;
  sim_ = std::make_unique<GripperSimulator>(sim);
  ASSERT_TRUE(activate());
  EXPECT_EQ(driver_->reading().fault_name, "");
}

TEST_F(GripperLifecycle, AGripperPowerCycledWhileUnpluggedIsNotReactivatedOnItsOwn) {
  DriverOptions driver;
  driver.reconnect_min_s = 0.02;
  driver.reconnect_max_s = 0.05;
  start({}, driver);
  ASSERT_TRUE(activate());
  driver_->set_command({0.6F, 1.0F, 0.5F});
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.status.gOBJ == ObjectStatus::kAtPosition; }, 3.0));
  sim_->unplug();
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.fault_name == "device_lost"; }, 1.0));
  sim_->power_cycle();
  sim_->clear_frames();
  sim_->replug();
  ASSERT_TRUE(step_until([](const GripperReading& r) { return r.state == msg::LIFECYCLE_INACTIVE; }, 2.0));
  EXPECT_EQ(driver_->reading().fault_name, "not_activated");
  step_for(0.2);
  const auto frames = sim_->frames();
  EXPECT_TRUE(std::none_of(frames.begin(), frames.end(), [](const ReceivedFrame& f) { return f.command.has_value(); }));
  driver_->request_reactivation();
  ASSERT_TRUE(activate());
}

}  // namespace
}  // namespace egomi::gripper::testing
