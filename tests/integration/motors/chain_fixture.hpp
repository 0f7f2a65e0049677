// A MotorChain on the userspace CAN bus against the DM motor simulator (SimBusRunner) in the
// same process: real UDP multicast on loopback between them, a bus of its own per test, and
// a sniffer endpoint on the same bus that records every MIT command the chain sends.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"
#include "services/dm/motor_spec.hpp"
#include "services/dm/sim_bus_runner.hpp"
#include "services/motors/motor_chain.hpp"
#include "tests/support/dds_harness.hpp"

namespace egomi::motors::testing {

namespace dm = can::dm;

// A bus URL no other test process uses at the same time: a group per fixture instance, a
// port per process. In the QEMU guest (EGOMI_REQUIRE_CAN=1, tests/qemu) the same tests run
// on SocketCAN over vcan0 instead, one test at a time.
inline bool on_socketcan() {
  const char* v = std::getenv("EGOMI_REQUIRE_CAN");
  return v != nullptr && std::string(v) == "1";
}

inline std::string unique_bus_url() {
  if (on_socketcan()) return "socketcan:vcan0";
  static std::atomic<int> next{0};
  const int n = next++;
  return "udp:239.74." + std::to_string(170 + (n / 250) % 50) + "." + std::to_string(1 + n % 250) + ":" +
         std::to_string(20000 + getpid() % 30000);
}

// The YAM neck as in deploy/config/neck_driver.yaml, at `rate_hz`.
inline ChainConfig yam_chain(const std::string& bus_url, double rate_hz = 250.0) {
  const double lo[] = {-2.61799, 0.0, 0.0, -1.69297, -1.5708, -2.0944};
  const double hi[] = {3.14159, 3.66519, 3.14159, 1.5708, 1.5708, 2.0944};
  ChainConfig c;
  c.group = "neck";
  c.bus_url = bus_url;
  c.rate_hz = rate_hz;
  // Tests share a loaded machine with other tests (and the QEMU guest's vCPU stalls for tens
  // of milliseconds under TCG): a motor is declared lost only after half a second (the test of
  // that check drops replies for longer), and the motors' own TIMEOUT register is half a
  // second too, so a stalled chain thread does not trip the motor's lost-communication fault.
  c.motor_lost_s = 0.5;
  c.motor_timeout_s = 0.5;
  for (uint32_t i = 0; i < 6; ++i) {
    MotorConfig m;
    m.joint = "neck_" + std::to_string(i);
    m.id = i + 1;
    m.master_id = i + 1 + 0x10;
    m.model = i < 3 ? dm::MotorModel::kDM4340 : dm::MotorModel::kDM4310;
    m.min_rad = lo[i];
    m.max_rad = hi[i];
    m.kp_Nm_per_rad = i < 3 ? 80 : 10;
    m.kd_Nm_s_per_rad = i < 3 ? 5 : 1.5;
    m.damping_kd_Nm_s_per_rad = m.kd_Nm_s_per_rad;
    m.max_velocity_rad_s = 3.0;
    m.max_acceleration_rad_s2 = 20.0;
    c.motors.push_back(m);
  }
  return c;
}

// One MIT frame the chain sent, as the sniffer saw it.
struct SeenCommand {
  int64_t mono_ns = 0;     // when the sniffer got it
  int64_t sent_real_ns = 0;  // the sender's CLOCK_REALTIME stamp in the datagram
  uint32_t motor_id = 0;
  uint32_t kp_raw = 0;  // 12-bit kp field: 0 means damping (kp = 0)
};

class ChainOnSim : public ::testing::Test {
 protected:
  // Starts the simulator with `motors`, the sniffer, then the chain (unless start_chain false);
  // `on_state` gets the chain's snapshot of every cycle, on the chain's control thread.
  void start(std::vector<dm::MotorConfig> motors, ChainConfig config, bool start_chain = true,
             MotorChain::StateCallback on_state = nullptr) {
    const std::string url = config.bus_url;
    url_ = url;
    dm::SimRunnerOptions o;
    o.bus_url = url;
    o.bank.motors = std::move(motors);
    sim_ = std::make_unique<dm::SimBusRunner>(o);
    sim_->start();
    sniffer_bus_ = can::open_bus(url);
    sniffer_ = std::thread([this] { sniff(); });
    chain_ = std::make_unique<MotorChain>(std::move(config), can::open_bus(url), errors_, loop_,
                                          std::move(on_state));
    if (start_chain) chain_->start();
  }

  void TearDown() override {
    if (chain_) chain_->stop();
    stop_sniffer_ = true;
    if (sniffer_.joinable()) sniffer_.join();
    if (sim_) sim_->stop();
  }

  void sniff() {
    can::CanFrame f;
    while (!stop_sniffer_) {
      if (sniffer_bus_->receive(&f, monotonic_ns() + 20'000'000) != can::RecvStatus::kFrame) continue;
      if (f.error || f.len != 8 || f.id < 1 || f.id > 8) continue;
      if (dm::decode_special(f.payload())) continue;
      const uint32_t kp_raw = (static_cast<uint32_t>(f.data[3] & 0xF) << 8) | f.data[4];
      std::lock_guard lock(seen_mutex_);
      seen_.push_back({monotonic_ns(), f.stamp_ns, f.id, kp_raw});
    }
  }
  std::vector<SeenCommand> seen() {
    std::lock_guard lock(seen_mutex_);
    return seen_;
  }
  // The chain's send stamp (CLOCK_REALTIME) of the frame after t_real_ns by which each of the
  // `motors` motors has had a damping frame (kp = 0): the moment the whole chain was damped;
  // 0 if not yet.
  int64_t all_damped_after(int64_t t_real_ns, std::size_t motors = 6) {
    std::set<uint32_t> damped;
    for (const auto& c : seen()) {
      if (c.sent_real_ns <= t_real_ns || c.kp_raw != 0) continue;
      damped.insert(c.motor_id);
      if (damped.size() == motors) return c.sent_real_ns;
    }
    return 0;
  }
  // The most position-control frames (kp > 0) any one motor got with a send stamp in
  // (from_real_ns, to_real_ns]: the control cycles the chain ran in that span, counted on the
  // bus, so that a loaded machine's longer cycles do not count against the chain.
  std::size_t cycles_controlled_between(int64_t from_real_ns, int64_t to_real_ns) {
    std::map<uint32_t, std::size_t> per_motor;
    for (const auto& c : seen()) {
      if (c.sent_real_ns > from_real_ns && c.sent_real_ns <= to_real_ns && c.kp_raw != 0) ++per_motor[c.motor_id];
    }
    std::size_t most = 0;
    for (const auto& [motor, n] : per_motor) most = std::max(most, n);
    return most;
  }

  bool lifecycle_is(ChainLifecycle l, double timeout_s) {
    return egomi::testing::wait_until([&] { return chain_->snapshot().lifecycle == l; }, timeout_s);
  }
  uint64_t cycles() { return chain_->snapshot().cycle; }
  uint64_t count(const std::string& reason) {
    for (const auto& [r, n] : errors_.snapshot()) {
      if (r == "neck/" + reason) return n;
    }
    return 0;
  }
  JointTargets targets(const std::array<double, 6>& q) {
    JointTargets t;
    t.count = 6;
    for (std::size_t i = 0; i < 6; ++i) t.position_rad[i] = q[i];
    return t;
  }
  // Streams `q` at 25 Hz for duration_s (the commander's rate).
  void stream(const std::array<double, 6>& q, double duration_s) {
    const int64_t end = monotonic_ns() + s_to_ns(duration_s);
    while (monotonic_ns() < end) {
      chain_->set_targets(targets(q));
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
  }
  // The simulated motors' true positions are all within tol_rad of q.
  bool sim_at(const std::array<double, 6>& q, double tol_rad) {
    const auto st = sim_->status();
    if (st.size() < 6) return false;
    for (std::size_t i = 0; i < 6; ++i) {
      if (std::abs(st[i].position_rad - q[i]) > tol_rad) return false;
    }
    return true;
  }
  // Every simulated motor's command in force is damping (kp = 0, kd > 0).
  bool sim_all_damped(std::size_t skip_id = 0) {
    for (const auto& s : sim_->status()) {
      if (s.id == skip_id) continue;
      if (s.command.kp_Nm_per_rad != 0.0 || s.command.kd_Nm_s_per_rad <= 0.0) return false;
    }
    return true;
  }

  std::string url_;
  ErrorCounters errors_;
  LoopMonitor loop_{"neck", 250.0, 1.0};
  std::unique_ptr<dm::SimBusRunner> sim_;
  std::unique_ptr<can::CanBus> sniffer_bus_;
  std::thread sniffer_;
  std::atomic<bool> stop_sniffer_{false};
  std::mutex seen_mutex_;
  std::vector<SeenCommand> seen_;
  std::unique_ptr<MotorChain> chain_;
};

}  // namespace egomi::motors::testing
