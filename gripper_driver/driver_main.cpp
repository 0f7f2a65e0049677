// egomi_gripper_driver: one Robotiq 2F-85 on one serial device. gripper/{side}/command in
// (reliable), gripper/{side}/state out (one sample per status read, best effort); the
// driver's lifecycle on health; bad commands (NaN or out of [0, 1]) rejected and counted.
// Wiring only: configuration, node, loop; the behaviour is GripperDriver's.
#include <spdlog/spdlog.h>

#include "egomi_msgs/EStop.h"

#include <cmath>

#include "egomi_msgs/EStop.h"
#include "egomi_msgs/Gripper.h"
#include "gripper_driver/gripper_driver.hpp"
#include "services/core/clock.hpp"
#include "services/dds/lifecycle_name.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"

namespace {

using egomi::gripper::DriverOptions;

class GripperDriverService final : public egomi::dds::Service {
 public:
  void configure(const egomi::config::Section& s) override {
    using egomi::config::Range;
    side_ = s.one_of("side", {"left", "right"}, "left");
    auto& serial = options_.serial;
    serial.device = s.get<std::string>("device", "/dev/ttyUSB0");
    serial.baud = s.get<int>("baud", 115200, Range::positive());
    serial.parity = s.one_of("parity", {"N", "E", "O"}, "N")[0];
    serial.slave = s.get<uint8_t>("slave", 9, Range{1, 247});
    serial.response_timeout_s = s.get<double>("response_timeout_s", 0.02, Range{0.001, 1.0});
    options_.poll_rate_hz = s.get<double>("poll_rate_hz", 125.0, Range{1.0, 200.0});
    options_.min_request_interval_s = s.get<double>("min_request_interval_s", 0.005, Range{0.005, 1.0});
    options_.activation_timeout_s = s.get<double>("activation_timeout_s", 5.0, Range::positive());
    options_.no_response_fault_s = s.get<double>("no_response_fault_s", 0.25, Range::positive());
    options_.activate_on_start = s.get<bool>("activate_on_start", true);
    options_.reconnect_min_s = s.get<double>("reconnect_min_s", 0.05, Range::positive());
    options_.reconnect_max_s = s.get<double>("reconnect_max_s", 2.0, Range::positive());
    const egomi::config::Section cal = s.optional_child("calibration");
    options_.measure_calibration = cal.one_of("mode", {"configured", "measure"}, "configured") == "measure";
    const auto open_raw = cal.get<uint8_t>("open_raw", 3);
    const auto closed_raw = cal.get<uint8_t>("closed_raw", 228);
    if (open_raw >= closed_raw) {
      cal.fail("open_raw", "open_raw (" + std::to_string(open_raw) + ") must be below closed_raw (" +
                               std::to_string(closed_raw) + ")");
    }
    options_.calibration = egomi::gripper::Calibration(open_raw, closed_raw);
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    using egomi::msg::GripperCommand;
    using egomi::msg::GripperState;
    auto& errors = node.health().errors();
    egomi::gripper::GripperDriver driver(options_, errors);
    auto& nan_closure = errors.counter("nan_closure");
    auto& nan_speed_force = errors.counter("nan_speed_force");
    auto& out_of_range = errors.counter("command_out_of_range");
    auto& reactivations = errors.counter("reactivate_requested");
    auto& estop_dropped = errors.counter("command_during_estop");
    auto writer = node.writer<GripperState>(egomi::dds::topics::gripper_state(side_),
                                            egomi::dds::QosProfile::kSensor);
    auto reader = node.reader<GripperCommand>(
        egomi::dds::topics::gripper_command(side_), egomi::dds::QosProfile::kCommand,
        [&](const GripperCommand& c, const egomi::dds::SampleMeta&) {
          if (c.reactivate()) {
            reactivations.increment();
            driver.request_reactivation();
            return;
          }
          if (!std::isfinite(c.closure())) return nan_closure.increment();
          if (!std::isfinite(c.speed()) || !std::isfinite(c.force())) return nan_speed_force.increment();
          const auto in_unit = [](float v) { return v >= 0.0F && v <= 1.0F; };
          if (!in_unit(c.closure()) || !in_unit(c.speed()) || !in_unit(c.force())) {
            return out_of_range.increment();
          }
          if (!driver.set_command({c.closure(), c.speed(), c.force()})) estop_dropped.increment();
        });
    // system/estop: stop the fingers where they are; commands are dropped until its release.
    auto estop_reader = node.reader<egomi::msg::EStop>(
        std::string(egomi::dds::topics::kEStop), egomi::dds::QosProfile::kLatched,
        [&](const egomi::msg::EStop& e, const egomi::dds::SampleMeta&) {
          driver.set_estop(e.engaged());
          spdlog::warn("e-stop {} by {}: {}", e.engaged() ? "ENGAGED" : "released", e.source().to_string(),
                       e.reason().to_string());
          node.health().set_message(e.engaged() ? "e-stop engaged by " + e.source().to_string() : "");
        });
    auto& loop = node.health().add_loop("bus", options_.poll_rate_hz, 1.0);
    node.ready();
    spdlog::info("gripper {} on {} (slave {}, {} baud), polling at {} Hz", side_,
                 options_.serial.device, options_.serial.slave, options_.serial.baud,
                 options_.poll_rate_hz);
    uint32_t seq = 0;
    auto last_state = egomi::msg::LIFECYCLE_FINALIZED;
    std::string last_fault = "-";
    while (!shutdown.requested()) {
      // At most 1 ms asleep, so that an e-stop's stop goes out without waiting for the next poll.
      const double wait_s = std::min(egomi::ns_to_s(driver.next_due_mono_ns() - egomi::monotonic_ns()), 0.001);
      if (wait_s > 0 && shutdown.wait_for(wait_s)) break;
      const int64_t t0 = egomi::monotonic_ns();
      if (!driver.step()) continue;
      const auto& r = driver.reading();
      loop.record(egomi::ns_to_s(egomi::monotonic_ns() - t0));
      if (r.state != last_state || r.fault_name != last_fault) {
        node.health().set_state(r.state);
        node.health().set_message(r.fault_name.empty() ? "" : "fault: " + r.fault_name);
        spdlog::info("state {} fault '{}'", egomi::dds::lifecycle_name(r.state), r.fault_name);
        last_state = r.state;
        last_fault = r.fault_name;
      }
      GripperState m;
      m.stamp_ns(r.have_status ? r.stamp_ns : egomi::realtime_ns());
      m.seq(seq++);
      m.driver_state(r.state);
      m.activated(r.status.activated());
      m.closure(r.closure);
      m.position_raw(r.status.gPO);
      m.requested_raw(r.status.gPR);
      m.current_A(r.current_A);
      m.object(static_cast<egomi::msg::GripperObject>(r.status.gOBJ));
      m.fault_code(r.status.gFLT);
      m.fault_code_kflt(r.status.kFLT);
      m.fault_name(r.fault_name.substr(0, 32));
      if (!writer->write(m)) errors.count("write_failed");
    }
    node.health().set_state(egomi::msg::LIFECYCLE_FINALIZED);
    return 0;
  }

 private:
  std::string side_ = "left";
  DriverOptions options_;
};

}  // namespace

int main(int argc, char** argv) {
  GripperDriverService service;
  return egomi::dds::service_main(argc, argv, "gripper_driver",
                                  "Robotiq 2F-85 gripper driver over Modbus RTU", service);
}
