// egomi_motor_sim (`./egomi motor-sim`): N simulated Damiao motors on one CAN bus, either
// transport (--bus udp:... or socketcan:...). Prints a ready line once it listens, then
// takes commands on stdin, one per line (ID is a motor id, decimal or 0x-hex, or `all`):
//   fault ID overcurrent|lost_comm|overvoltage|undervoltage|mosfet_overtemp|coil_overtemp|overload|0xN
//   clear-error ID          as the clear-error frame: a faulted motor becomes disabled
//   drop ID N               drop the motor's next N replies
//   drop-rate ID PERCENT    drop that share of its replies from now on
//   garbage N               emit N malformed frames (random bytes and wrong lengths on master
//                           ids, frames on unused ids)
//   clear                   every motor: faults cleared, no drops
//   status                  one line per motor
// Every command is acknowledged on stdout ("motor-sim: ok ..." or "motor-sim: error ...").
// Flags set the keys' defaults; the config section (motor_sim) overrides them. Each motor
// starts at rest at its entry of initial_position_rad (--initial-position-rad), in the motor's
// own frame, in the order of the motor list; without it every motor starts at 0.

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "services/can/bus_url.hpp"
#include "services/core/stdin_commands.hpp"
#include "services/dds/service_main.hpp"
#include "services/dm/motor_spec.hpp"
#include "services/dm/sim_bus_runner.hpp"

namespace {

using namespace egomi::can::dm;

std::optional<uint8_t> parse_fault(const std::string& name) {
  static const std::pair<const char*, MotorState> kNames[] = {
      {"overcurrent", MotorState::kOverCurrent},
      {"lost_comm", MotorState::kLostCommunication},
      {"overvoltage", MotorState::kOverVoltage},
      {"undervoltage", MotorState::kUnderVoltage},
      {"mosfet_overtemp", MotorState::kMosfetOverTemperature},
      {"coil_overtemp", MotorState::kCoilOverTemperature},
      {"overload", MotorState::kOverload},
  };
  for (const auto& [n, s] : kNames) {
    if (name == n) return static_cast<uint8_t>(s);
  }
  std::size_t used = 0;
  const int code = std::stoi(name, &used, 0);
  if (used != name.size() || code < 0 || code > 0xF) return std::nullopt;
  return static_cast<uint8_t>(code);
}

class MotorSimService final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--bus", bus_, "bus URL: udp:[GROUP:PORT][?...] or socketcan:IFACE")->capture_default_str();
    app.add_option("--motors", motors_, "ID:MODEL[:MASTER_ID],... e.g. 1:DM4340,2:DM4340,4:DM4310");
    app.add_option("--preset", preset_, "yam, yam_gripper or openarm (when --motors is not given)")
        ->capture_default_str();
    app.add_option("--bitrate", bitrate_, "nominal bitrate for the bus timing, bit/s")->capture_default_str();
    app.add_option("--timing", timing_, "frame bit count: exact (stuffed), nominal or worst_case")
        ->capture_default_str();
    app.add_option("--ctrl-mode", ctrl_mode_, "CTRL_MODE at power-up: 1 MIT, 2 pos-vel, 3 vel, 4 pos-force")
        ->capture_default_str();
    app.add_option("--timeout-register", timeout_register_, "TIMEOUT at power-up, units of 50 us (0: off)")
        ->capture_default_str();
    app.add_option("--reply-latency-s", reply_latency_s_, "motor processing time before a reply")
        ->capture_default_str();
    app.add_option("--seed", seed_, "seed of drop rates and garbage bytes")->capture_default_str();
    app.add_option("--initial-position-rad", initial_position_rad_,
                   "each motor's position at start, rad, motor frame, comma-separated in the order "
                   "of the motor list (default: all 0)")
        ->delimiter(',');
  }

  void configure(const egomi::config::Section& s) override {
    using egomi::config::Range;
    o_.bus_url = s.get<std::string>("bus", bus_);
    const std::string motors = s.get<std::string>("motors", motors_);
    const std::string preset = s.get<std::string>("preset", preset_);
    o_.bank.bitrate_bps = s.get<int64_t>("bitrate", bitrate_, Range{10'000, 8'000'000});
    const std::string timing = s.get<std::string>("timing", timing_);
    if (!parse_bit_timing(timing.c_str(), &o_.bank.timing)) {
      s.fail("timing", "expected exact, nominal or worst_case, found '" + timing + "'");
    }
    o_.bank.reply_latency_s = s.get<double>("reply_latency_s", reply_latency_s_, Range{0.0, 0.01});
    o_.bank.seed = s.get<uint32_t>("seed", seed_);
    o_.tick_s = s.get<double>("tick_s", 0.001, Range{1e-5, 0.1});
    MotorConfig defaults;
    defaults.ctrl_mode = static_cast<ControlMode>(s.get<uint32_t>("ctrl_mode", ctrl_mode_, Range{1, 4}));
    defaults.timeout_register = s.get<uint32_t>("timeout_register", timeout_register_);
    defaults.physics.friction_Nm_s_per_rad =
        s.get<double>("friction_Nm_s_per_rad", defaults.physics.friction_Nm_s_per_rad, Range::non_negative());
    defaults.physics.coulomb_friction_Nm =
        s.get<double>("coulomb_friction_Nm", defaults.physics.coulomb_friction_Nm, Range::non_negative());
    defaults.physics.damping_kd_Nm_s_per_rad =
        s.get<double>("damping_kd_Nm_s_per_rad", defaults.physics.damping_kd_Nm_s_per_rad, Range::non_negative());
    defaults.physics.inertia_kg_m2 = s.get<double>("inertia_kg_m2", 0.0, Range::non_negative());
    try {
      o_.bank.motors = motors.empty() ? preset_motor_list(preset, defaults) : parse_motor_list(motors, defaults);
    } catch (const MotorSpecError& e) {
      s.fail(motors.empty() ? "preset" : "motors", e.what());
    }
    const auto initial = s.get<std::vector<double>>("initial_position_rad", initial_position_rad_);
    if (!initial.empty() && initial.size() != o_.bank.motors.size()) {
      s.fail("initial_position_rad", "expected one position per motor (" +
                                         std::to_string(o_.bank.motors.size()) + "), found " +
                                         std::to_string(initial.size()));
    }
    for (std::size_t i = 0; i < initial.size(); ++i) {
      auto& m = o_.bank.motors[i];
      const double pmax_rad = model_limits(m.model).pmax_rad;
      if (!(std::abs(initial[i]) <= pmax_rad)) {
        s.fail("initial_position_rad", "motor " + std::to_string(m.id) + ": " +
                                           std::to_string(initial[i]) +
                                           " rad is outside its position range ±" +
                                           std::to_string(pmax_rad));
      }
      m.initial_position_rad = initial[i];
    }
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    std::unique_ptr<SimBusRunner> sim;
    try {
      sim = std::make_unique<SimBusRunner>(o_);
    } catch (const std::exception& e) {
      spdlog::critical("motor-sim: cannot open bus '{}': {}", o_.bus_url, e.what());
      return 1;
    }
    sim->start();
    std::printf("motor-sim: listening on %s at %lld bit/s (%s timing): %s\n", sim->bus_name().c_str(),
                static_cast<long long>(o_.bank.bitrate_bps), bit_timing_name(o_.bank.timing),
                describe_motor_list(o_.bank.motors).c_str());
    std::fflush(stdout);
    node.ready();
    egomi::run_stdin_commands(
        shutdown, [&](const std::string& line) { handle(*sim, line); },
        [](const std::string& line, const std::exception& e) { reply(false, "'" + line + "': " + e.what()); });
    sim->stop();
    const auto c = sim->counters();
    spdlog::info("motor-sim: received {} frames, sent {}, send errors {}, receive errors {}, worst send lateness {} us",
                 c.frames_received, c.frames_sent, c.send_errors, c.receive_errors, c.max_send_late_ns / 1000);
    return 0;
  }

 private:
  static void reply(bool ok, const std::string& text) {
    std::printf("motor-sim: %s %s\n", ok ? "ok" : "error", text.c_str());
    std::fflush(stdout);
  }

  // The motors `arg` names: one id or all of them.
  static std::vector<uint16_t> ids(const SimBusRunner& sim, const std::string& arg) {
    std::vector<uint16_t> out;
    if (arg == "all") {
      for (const auto& s : sim.status()) out.push_back(s.id);
      return out;
    }
    std::size_t used = 0;
    const int id = std::stoi(arg, &used, 0);
    if (used != arg.size() || !sim.status(static_cast<uint16_t>(id))) throw std::invalid_argument("no motor " + arg);
    out.push_back(static_cast<uint16_t>(id));
    return out;
  }

  static void handle(SimBusRunner& sim, const std::string& line) {
    std::istringstream in(line);
    std::string verb, a, b;
    in >> verb >> a >> b;
    if (verb.empty()) return;
    if (verb == "fault") {
      const auto code = parse_fault(b);
      if (!code) throw std::invalid_argument("fault code " + b + " is not 0x0..0xF");
      for (uint16_t id : ids(sim, a)) sim.inject_fault_code(id, *code);
      reply(true, line + " (" + std::string(state_name(*code)) + ")");
    } else if (verb == "clear-error") {
      for (uint16_t id : ids(sim, a)) sim.clear_error(id);
      reply(true, line);
    } else if (verb == "drop") {
      const int n = std::stoi(b);
      for (uint16_t id : ids(sim, a)) sim.drop_next_replies(id, n);
      reply(true, line);
    } else if (verb == "drop-rate") {
      const double percent = std::stod(b);
      if (percent < 0.0 || percent > 100.0) throw std::invalid_argument("percent outside 0..100");
      for (uint16_t id : ids(sim, a)) sim.set_drop_rate(id, percent / 100.0);
      reply(true, line);
    } else if (verb == "garbage") {
      const int n = std::stoi(a);
      if (n < 0 || n > 100000) throw std::invalid_argument("N outside 0..100000");
      sim.emit_garbage(n);
      reply(true, line);
    } else if (verb == "clear") {
      sim.clear_injections();
      reply(true, line);
    } else if (verb == "status") {
      for (const auto& s : sim.status()) {
        std::printf("motor 0x%02X %s master 0x%02X state %s mode %u timeout %u p %.4f rad v %.4f rad/s t %.3f Nm "
                    "temp %.1f/%.1f C frames %llu replies %llu dropped %llu\n",
                    s.id, std::string(model_name(s.model)).c_str(), s.master_id, std::string(state_name(s.state)).c_str(),
                    static_cast<unsigned>(s.ctrl_mode), s.timeout_register, s.position_rad, s.velocity_rad_s,
                    s.torque_Nm, s.temp_mosfet_C, s.temp_rotor_C, static_cast<unsigned long long>(s.counters.frames),
                    static_cast<unsigned long long>(s.replies), static_cast<unsigned long long>(s.replies_dropped));
      }
      reply(true, line);
    } else {
      reply(false, "unknown command '" + verb + "' (fault, clear-error, drop, drop-rate, garbage, clear, status)");
    }
  }

  std::string bus_ = "udp:";
  std::string motors_;
  std::string preset_ = "yam";
  int64_t bitrate_ = 1'000'000;
  std::string timing_ = "exact";
  uint32_t ctrl_mode_ = 1;
  uint32_t timeout_register_ = 0;
  double reply_latency_s_ = 0.0;
  uint32_t seed_ = 1;
  std::vector<double> initial_position_rad_;
  SimRunnerOptions o_;
};

}  // namespace

int main(int argc, char** argv) {
  MotorSimService service;
  return egomi::dds::service_main(argc, argv, "motor_sim", "Damiao (DM) motor simulator on a CAN bus", service);
}
