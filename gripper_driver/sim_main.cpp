// egomi_gripper_sim (`./egomi gripper-sim`): a simulated Robotiq 2F-85 on a pseudo-terminal.
// Prints the device path to open, then takes commands on stdin, one per line:
//   fault 0x0E | clear | object 120 | object none | unplug | replug | status
// Flags set the keys' defaults; the config section (gripper_sim) overrides them.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <sstream>

#include "gripper_driver/gripper_simulator.hpp"
#include "services/core/stdin_commands.hpp"
#include "services/dds/service_main.hpp"

namespace {

using egomi::gripper::GripperSimulator;

class GripperSimService final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--link", link_, "stable symlink to the pty slave for the driver's `device`");
    app.add_option("--object-raw", object_raw_, "gPO where closing meets an object (-1: none)");
    app.add_option("--activation-s", activation_s_, "activation time");
    app.add_option("--crc-error-rate", crc_error_rate_, "probability of a reply with a bad CRC");
    app.add_option("--silent-rate", silent_rate_, "probability of no reply");
  }

  void configure(const egomi::config::Section& s) override {
    using egomi::config::Range;
    o_.link_path = s.get<std::string>("link", link_);
    o_.slave = s.get<uint8_t>("slave", 9, Range{1, 247});
    o_.baud = s.get<int>("baud", 115200, Range::positive());
    o_.turnaround_s = s.get<double>("turnaround_s", 0.0005, Range::non_negative());
    o_.crc_error_rate = s.get<double>("crc_error_rate", crc_error_rate_, Range{0.0, 1.0});
    o_.silent_rate = s.get<double>("silent_rate", silent_rate_, Range{0.0, 1.0});
    o_.seed = s.get<uint32_t>("seed", 1);
    o_.model.activation_s = s.get<double>("activation_s", activation_s_, Range::non_negative());
    o_.model.open_raw = s.get<uint8_t>("open_raw", 3);
    o_.model.closed_raw = s.get<uint8_t>("closed_raw", 228);
    const int object = s.get<int>("object_raw", object_raw_, Range{-1, 255});
    if (object >= 0) o_.model.object_raw = static_cast<uint8_t>(object);
    if (o_.model.open_raw >= o_.model.closed_raw) s.fail("open_raw", "must be below closed_raw");
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    GripperSimulator sim(o_);
    std::printf("gripper-sim: device %s (slave %d, %d baud)\n", sim.device_path().c_str(), o_.slave, o_.baud);
    std::fflush(stdout);
    node.ready();
    egomi::run_stdin_commands(
        shutdown, [&](const std::string& line) { handle(sim, line); },
        [](const std::string& line, const std::exception& e) { spdlog::warn("bad command '{}': {}", line, e.what()); });
    return 0;
  }

 private:
  static void handle(GripperSimulator& sim, const std::string& line) {
    std::istringstream in(line);
    std::string verb, arg;
    in >> verb >> arg;
    if (verb == "fault") {
      sim.inject_fault(static_cast<uint8_t>(std::stoi(arg, nullptr, 0)));
    } else if (verb == "clear") {
      sim.clear_fault();
    } else if (verb == "object") {
      sim.set_object_raw(arg == "none" ? std::nullopt
                                       : std::optional<uint8_t>(static_cast<uint8_t>(std::stoi(arg, nullptr, 0))));
    } else if (verb == "unplug") {
      sim.unplug();
    } else if (verb == "replug") {
      sim.replug();
      std::printf("gripper-sim: device %s\n", sim.device_path().c_str());
    } else if (verb == "status") {
      const auto s = sim.status();
      std::printf("gSTA %d gOBJ %d gFLT 0x%02X gPR %d gPO %d gCU %d\n", static_cast<int>(s.gSTA),
                  static_cast<int>(s.gOBJ), s.gFLT, s.gPR, s.gPO, s.gCU);
    } else if (!verb.empty()) {
      spdlog::warn("unknown command '{}' (fault N, clear, object N|none, unplug, replug, status)", verb);
    }
    std::fflush(stdout);
  }

  std::string link_ = "/tmp/egomi-gripper-sim";
  int object_raw_ = -1;
  double activation_s_ = 1.5;
  double crc_error_rate_ = 0.0;
  double silent_rate_ = 0.0;
  egomi::gripper::SimulatorOptions o_;
};

}  // namespace

int main(int argc, char** argv) {
  GripperSimService service;
  return egomi::dds::service_main(argc, argv, "gripper_sim",
                                  "Robotiq 2F-85 simulator: Modbus RTU slave on a pseudo-terminal", service);
}
