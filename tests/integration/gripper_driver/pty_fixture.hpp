// Shared set-up of the pty tests: a simulator on its own pty (unique link per test), a
// driver on it, and bounded waits that step the driver's loop until a condition holds.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "gripper_driver/gripper_driver.hpp"
#include "gripper_driver/gripper_simulator.hpp"
#include "services/core/clock.hpp"

namespace egomi::gripper::testing {

inline std::string unique_link() {
  static std::atomic<int> n{0};
  return "/tmp/egomi-gripper-test-" + std::to_string(getpid()) + "-" + std::to_string(n++);
}

inline uint64_t count_of(const ErrorCounters& errors, const std::string& reason) {
  for (const auto& [name, value] : errors.snapshot()) {
    if (name == reason) return value;
  }
  return 0;
}

class PtyFixture : public ::testing::Test {
 protected:
  void start(SimulatorOptions sim = {}, DriverOptions driver = {}) {
    sim.link_path = unique_link();
    if (sim.model.activation_s == GripperModelOptions{}.activation_s) sim.model.activation_s = 0.2;
    sim_ = std::make_unique<GripperSimulator>(sim);
    driver.serial.device = sim_->device_path();
    driver_ = std::make_unique<GripperDriver>(driver, errors_);
  }

  // Steps the driver until `done` holds or timeout_s passes; sleeps only until the next
  // transaction is due.
  bool step_until(const std::function<bool(const GripperReading&)>& done, double timeout_s) {
    const int64_t end = monotonic_ns() + s_to_ns(timeout_s);
    while (monotonic_ns() < end) {
      driver_->step();
      if (done(driver_->reading())) return true;
      const int64_t wait = std::min(driver_->next_due_mono_ns(), end) - monotonic_ns();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    }
    return false;
  }
  // Steps the driver for duration_s (the behaviour over time is what is checked).
  void step_for(double duration_s) {
    step_until([](const GripperReading&) { return false; }, duration_s);
  }
  // Steps the driver through n more bus transactions (cycles, not time); false if that
  // takes longer than timeout_s (a sanity bound: a loaded host only makes cycles late).
  bool step_cycles(uint64_t n, double timeout_s = 5.0) {
    const uint64_t target = driver_->reading().transactions + n;
    return step_until([target](const GripperReading& r) { return r.transactions >= target; }, timeout_s);
  }
  bool activate() {
    return step_until([](const GripperReading& r) { return r.state == msg::LIFECYCLE_ACTIVE; }, 5.0);
  }

  ErrorCounters errors_;
  std::unique_ptr<GripperSimulator> sim_;
  std::unique_ptr<GripperDriver> driver_;
};

}  // namespace egomi::gripper::testing
