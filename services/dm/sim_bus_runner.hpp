// Puts a MotorBank on a real CanBus: a thread receives every frame, hands it to the bank at
// its CLOCK_MONOTONIC arrival time and sends each reply when the bank's bus timeline says its
// last bit is on the wire (a deadline-driven wait, never a sleep per frame). Between frames
// the motors are advanced at least every tick_s, so command timeouts fire on time.
//
// In-process use (the motor-chain tests):
//   SimRunnerOptions o;
//   o.bus_url = "udp:239.74.163.9:43210";        // or "socketcan:vcan0"
//   o.bank.motors = preset_motor_list("yam");     // or parse_motor_list("1:DM4340,...")
//   SimBusRunner sim(o);                          // opens the bus (throws BusUrlError/BusOpenError)
//   sim.start();
//   sim.inject_fault(3, MotorState::kOverCurrent); sim.drop_next_replies(2, 5); ...
//   sim.stop();                                   // also done by the destructor
//
// Threading: start(), stop() and the destructor from one owner thread; every injection and
// status method is safe from any thread (one mutex around the bank). Nothing throws out of
// the loop: a failing send or receive is counted (and logged, throttled) and the loop goes on;
// an exception inside an iteration is caught, counted in loop_errors and logged.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "services/can/can_bus.hpp"
#include "services/dm/motor_bank.hpp"

namespace egomi::can::dm {

struct SimRunnerOptions {
  std::string bus_url = "udp:";
  BankOptions bank;
  double tick_s = 0.001;  // longest wait without advancing the motors
  // SCHED_FIFO priority of the runner's thread (0: normal scheduling). Real motors answer in
  // hardware; a benchmark gives the simulator priority so that its wake-ups do not stand in
  // for the driver's latency. Refused without CAP_SYS_NICE (logged, runs normally).
  int realtime_priority = 0;
};

struct RunnerCounters {
  uint64_t frames_received = 0;
  uint64_t frames_sent = 0;
  uint64_t send_errors = 0;
  uint64_t receive_errors = 0;
  uint64_t loop_errors = 0;
  int64_t max_send_late_ns = 0;  // worst lateness of a send against its due time
};

class SimBusRunner {
 public:
  explicit SimBusRunner(const SimRunnerOptions& options);
  // On a bus the caller opened (a test's fake bus); options.bus_url is ignored.
  SimBusRunner(std::unique_ptr<CanBus> bus, const SimRunnerOptions& options);
  ~SimBusRunner();
  SimBusRunner(const SimBusRunner&) = delete;
  SimBusRunner& operator=(const SimBusRunner&) = delete;

  void start();  // starts the thread (no-op when running)
  void stop();   // stops and joins it; replies not yet due are discarded
  bool running() const { return thread_.joinable(); }
  const std::string& bus_name() const { return bus_->name(); }

  // Fault injection, any thread. `id` is a motor id; false when there is no such motor.
  bool inject_fault(uint16_t id, MotorState state);
  bool inject_fault_code(uint16_t id, uint8_t code);
  bool clear_error(uint16_t id);                      // as the clear-error frame
  bool drop_next_replies(uint16_t id, int n);
  bool set_drop_rate(uint16_t id, double fraction);   // 0..1
  void emit_garbage(int n);                           // sent within about tick_s
  void clear_injections();                            // all motors: faults cleared, no drops

  std::vector<MotorStatus> status() const;
  std::optional<MotorStatus> status(uint16_t id) const;
  BankCounters bank_counters() const;
  RunnerCounters counters() const;
  // Runs fn on the bank under the lock, with the current CLOCK_MONOTONIC time (anything the
  // methods above do not cover: write a register directly, read a motor's model state).
  void with_bank(const std::function<void(MotorBank& bank, int64_t now_ns)>& fn);

 private:
  void loop();
  void iterate();
  void send_due(int64_t now_ns);
  void enqueue(std::vector<TimedFrame> frames);

  SimRunnerOptions options_;
  std::unique_ptr<CanBus> bus_;
  int64_t tick_ns_;
  mutable std::mutex mutex_;  // bank_, pending_, counters_
  MotorBank bank_;
  std::deque<TimedFrame> pending_;  // ordered by send_ns (the timeline never goes back)
  RunnerCounters counters_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace egomi::can::dm
