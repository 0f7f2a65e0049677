// Benchmark `gripper` (./egomi bench gripper): the libmodbus driver against the simulated
// 2F-85 on a pty, whose replies are timed like a 115200-baud 8N1 line (10 bits a byte).
//  - poll: FC04 of the 3 status registers at the configured 125 Hz, and at the device's
//    200 Hz limit: achieved rate and cycle p99, transaction time next to the bus minimum
//    for the same 8 + 11 bytes computed in this run;
//  - command: a new closure at a random phase of the cycle until the status echoes it
//    (gPR): round trip, and the FC23 exchange alone next to its 17 + 11 byte minimum.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include "gripper_driver/gripper_driver.hpp"
#include "gripper_driver/gripper_simulator.hpp"
#include "gripper_driver/modbus_rtu.hpp"
#include "services/core/clock.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/bench/bench_options.hpp"

namespace {

using namespace egomi::gripper;
using egomi::bench::BenchReport;
using egomi::bench::BenchRow;
using egomi::bench::percentile;

constexpr int kBaud = 115200;

// Time on the wire of `bytes` at kBaud, 8N1.
double wire_ms(std::size_t bytes) { return 1e3 * static_cast<double>(bytes * 10) / kBaud; }

void wait_due(const GripperDriver& d) {
  const int64_t wait = d.next_due_mono_ns() - egomi::monotonic_ns();
  if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
}

bool activate(GripperDriver& d) {
  const int64_t end = egomi::monotonic_ns() + egomi::s_to_ns(10.0);
  while (egomi::monotonic_ns() < end) {
    d.step();
    if (d.reading().state == egomi::msg::LIFECYCLE_ACTIVE) return true;
    wait_due(d);
  }
  return false;
}

struct PollResult {
  double rate_hz = 0;
  double cycle_p99_ms = 0;
  double transaction_median_ms = 0;
  std::size_t reads = 0;
};

PollResult run_poll(double rate_hz, double duration_s, const std::string& link) {
  SimulatorOptions so;
  so.link_path = link;
  so.model.activation_s = 0.1;
  GripperSimulator sim(so);
  egomi::ErrorCounters errors;
  DriverOptions o;
  o.serial.device = sim.device_path();
  o.poll_rate_hz = rate_hz;
  GripperDriver d(o, errors);
  PollResult r;
  if (!activate(d)) return r;
  std::vector<double> cycles_ms, transactions_ms;
  const int64_t start = egomi::monotonic_ns();
  int64_t last_read = 0;
  uint64_t reads = d.reading().status_reads;
  while (egomi::monotonic_ns() - start < egomi::s_to_ns(duration_s)) {
    wait_due(d);
    const int64_t t0 = egomi::monotonic_ns();
    if (!d.step()) continue;
    const int64_t t1 = egomi::monotonic_ns();
    if (d.reading().status_reads == reads) continue;
    reads = d.reading().status_reads;
    transactions_ms.push_back(1e-6 * static_cast<double>(t1 - t0));
    if (last_read != 0) cycles_ms.push_back(1e-6 * static_cast<double>(t1 - last_read));
    last_read = t1;
  }
  r.reads = transactions_ms.size();
  r.rate_hz = static_cast<double>(r.reads) / egomi::ns_to_s(egomi::monotonic_ns() - start);
  r.cycle_p99_ms = percentile(cycles_ms, 0.99);
  r.transaction_median_ms = percentile(transactions_ms, 0.5);
  return r;
}

struct CommandResult {
  std::vector<double> round_trip_ms;
  std::vector<double> exchange_ms;
};

CommandResult run_commands(int count, const std::string& link) {
  SimulatorOptions so;
  so.link_path = link;
  so.model.activation_s = 0.1;
  GripperSimulator sim(so);
  egomi::ErrorCounters errors;
  DriverOptions o;
  o.serial.device = sim.device_path();
  GripperDriver d(o, errors);
  CommandResult r;
  if (!activate(d)) return r;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> phase_s(0.0, 1.0 / o.poll_rate_hz);
  for (int i = 0; i < count; ++i) {
    // The command lands at a random phase of the bus cycle, as a DDS callback would.
    const int64_t land = egomi::monotonic_ns() + egomi::s_to_ns(phase_s(rng));
    while (egomi::monotonic_ns() < land) {
      if (d.next_due_mono_ns() <= egomi::monotonic_ns()) d.step();
      const int64_t wait = std::min(land, d.next_due_mono_ns()) - egomi::monotonic_ns();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    }
    const float closure = (i % 2 == 0) ? 0.8F : 0.2F;
    const uint8_t raw = d.reading().calibration.position_raw(closure);
    const int64_t t0 = egomi::monotonic_ns();
    d.set_command({closure, 1.0F, 0.5F});
    while (d.reading().status.gPR != raw && egomi::monotonic_ns() - t0 < egomi::s_to_ns(1.0)) {
      wait_due(d);
      const int64_t s0 = egomi::monotonic_ns();
      d.step();
      if (d.reading().status.gPR == raw) r.exchange_ms.push_back(1e-6 * static_cast<double>(egomi::monotonic_ns() - s0));
    }
    if (d.reading().status.gPR == raw) r.round_trip_ms.push_back(1e-6 * static_cast<double>(egomi::monotonic_ns() - t0));
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Benchmark gripper: Robotiq 2F-85 driver round trip and poll rate on a pty", "gripper");
  egomi::bench::BenchOptions options;
  egomi::bench::add_bench_options(app, options);
  CLI11_PARSE(app, argc, argv);
  const std::string link = "/tmp/egomi-gripper-bench-" + std::to_string(getpid());
  const double poll_s = options.quick ? 1.0 : 10.0;
  const int commands = options.quick ? 50 : 500;

  // The bus minimum for the same frames, computed here from the frames the driver sends.
  const Registers cmd = CommandRegisters::go_to(100, 255, 128).to_registers();
  const std::size_t poll_bytes = read_input_registers_request(9, kStatusAddress, 3).size() + 11;
  const std::size_t rw_bytes = read_write_registers_request(9, kStatusAddress, 3, kCommandAddress, cmd).size() + 11;
  const double poll_min_ms = wire_ms(poll_bytes);
  const double rw_min_ms = wire_ms(rw_bytes);
  const double t35_ms = 1.75;  // Modbus RTU inter-frame silence above 19200 baud
  const double bus_max_hz = 1e3 / (poll_min_ms + 2 * t35_ms);
  const double device_max_hz = 200.0;

  const PollResult p125 = run_poll(125.0, poll_s, link);
  const PollResult p200 = run_poll(200.0, poll_s, link);
  const CommandResult c = run_commands(commands, link);
  const bool ok = p125.reads > 0 && p200.reads > 0 && !c.round_trip_ms.empty() &&
                  static_cast<int>(c.round_trip_ms.size()) == commands;

  BenchReport report("gripper");
  const std::string bus_poll = "bus minimum, " + std::to_string(poll_bytes) + " bytes at 115200 8N1";
  const std::string bus_rw = "bus minimum, " + std::to_string(rw_bytes) + " bytes at 115200 8N1";
  report.add(BenchRow::measured("poll FC04 at 125 Hz", "achieved_rate_hz", p125.rate_hz, "Hz")
                 .with_target(">= 100 Hz sustained", p125.rate_hz >= 100.0));
  report.add(BenchRow::measured("poll FC04 at 125 Hz", "cycle_p99_ms", p125.cycle_p99_ms, "ms")
                 .with_target("p99 cycle <= 15 ms", p125.cycle_p99_ms <= 15.0));
  report.add(BenchRow::measured("poll FC04 at 125 Hz", "transaction_median_ms", p125.transaction_median_ms, "ms")
                 .against(bus_poll, poll_min_ms));
  report.add(BenchRow::measured("poll FC04 at 200 Hz (device limit)", "achieved_rate_hz", p200.rate_hz, "Hz")
                 .against("device limit (5 ms between requests)", device_max_hz));
  report.add(BenchRow::measured("poll FC04 at 200 Hz (device limit)", "cycle_p99_ms", p200.cycle_p99_ms, "ms"));
  report.add(BenchRow::measured("bus limit, FC04 + 2 x t3.5", "max_rate_hz", bus_max_hz, "Hz"));
  report.add(BenchRow::measured("command FC23", "round_trip_median_ms", percentile(c.round_trip_ms, 0.5), "ms")
                 .against(bus_rw, rw_min_ms));
  report.add(BenchRow::measured("command FC23", "round_trip_p99_ms", percentile(c.round_trip_ms, 0.99), "ms")
                 .against(bus_rw, rw_min_ms)
                 .with_target("<= one 8 ms cycle + exchange (15 ms)", percentile(c.round_trip_ms, 0.99) <= 15.0));
  report.add(BenchRow::measured("command FC23", "exchange_median_ms", percentile(c.exchange_ms, 0.5), "ms")
                 .against(bus_rw, rw_min_ms));
  report.print_table();
  if (!options.json_path.empty()) report.write_json(options.json_path);
  if (!ok) std::fprintf(stderr, "gripper: a case produced no data or lost a command\n");
  return ok ? 0 : 1;
}
