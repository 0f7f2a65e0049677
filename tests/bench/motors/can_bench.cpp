// Benchmark `can`: the motor chain on simulated DM motors over the userspace CAN bus, with
// the simulator's bit timing at 1 Mbit/s (every frame occupies the bus for its bit time).
//   1. loop rate, chain run flat out, 7 and 8 motors, against the bus budget computed in the
//      same run from the same frames (2 frames per motor per cycle); target >= 90 %;
//   2. driver CPU per cycle, 8 motors (thread CPU time of the control thread), next to a bare
//      transport loop measured in the same run (the same sends and receives, no chain logic);
//      target <= 20 µs;
//   3. command-to-frame latency at 250 Hz: from set_targets() to the sniffer seeing the first
//      MIT frame that carries it, next to the bus's own one-way latency and half a period;
//   4. e-stop to damping and command loss to damping at 250 Hz, 6 motors: from set_estop(),
//      or from the moment the last command's command_timeout_s ran out, to the chain's send
//      stamp of the first damping frame, in ms and in the chain's control cycles (position-
//      control frames still sent after that moment), next to half a period + bus one-way.
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <deque>
#include <span>
#include <ctime>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"
#include "services/dm/bus_timing.hpp"
#include "services/dm/motor_spec.hpp"
#include "services/dm/sim_bus_runner.hpp"
#include "services/motors/motor_chain.hpp"
#include "tests/bench/bench_options.hpp"
#include "tests/bench/bench_report.hpp"

namespace {

using egomi::bench::BenchReport;
using egomi::bench::BenchRow;
namespace can = egomi::can;
namespace dm = egomi::can::dm;
namespace motors = egomi::motors;

int g_bus_index = 0;
std::string next_bus_url() {
  return "udp:239.74.190." + std::to_string(1 + g_bus_index++) + ":" + std::to_string(20000 + getpid() % 30000);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

int64_t thread_cpu_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

motors::ChainConfig chain_for(const std::vector<dm::MotorConfig>& sim, const std::string& url, double rate_hz,
                              double reply_timeout_s) {
  motors::ChainConfig c;
  c.group = "bench";
  c.bus_url = url;
  c.rate_hz = rate_hz;
  c.reply_timeout_s = reply_timeout_s;
  c.motor_lost_s = 1.0;
  c.command_timeout_s = 1.0;
  c.stop_damping_s = 0.0;
  for (const auto& s : sim) {
    motors::MotorConfig m;
    m.joint = "j" + std::to_string(s.id);
    m.id = s.id;
    m.master_id = s.master_id;
    m.model = s.model;
    m.min_rad = -3.0;
    m.max_rad = 3.0;
    m.kp_Nm_per_rad = 20.0;
    m.kd_Nm_s_per_rad = 1.0;
    m.damping_kd_Nm_s_per_rad = 1.0;
    c.motors.push_back(m);
  }
  return c;
}

std::unique_ptr<dm::SimBusRunner> start_sim(const std::vector<dm::MotorConfig>& motors_, const std::string& url) {
  dm::SimRunnerOptions o;
  o.bus_url = url;
  o.bank.motors = motors_;
  o.bank.bitrate_bps = 1'000'000;
  o.bank.timing = dm::BitTiming::kExact;
  o.realtime_priority = 45;
  auto sim = std::make_unique<dm::SimBusRunner>(o);
  sim->start();
  return sim;
}

bool wait_active(const motors::MotorChain& chain, double timeout_s) {
  const int64_t end = egomi::monotonic_ns() + egomi::s_to_ns(timeout_s);
  while (egomi::monotonic_ns() < end) {
    if (chain.snapshot().lifecycle == motors::ChainLifecycle::kActive) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

motors::JointTargets hold_targets(std::size_t n) {
  motors::JointTargets t;
  t.count = n;
  return t;
}

struct RateResult {
  double rate_hz = 0.0;
  double bus_s_per_cycle = 0.0;  // the simulator's bus time per chain cycle (bit timing)
  double cpu_per_cycle_us = 0.0;
  uint64_t lost = 0;
  uint64_t cycles = 0;
  bool ok = false;
};

// The chain flat out: rate cap far above the bus budget, a reply window longer than a
// cycle, so each cycle ends when the last reply is in.
RateResult run_rate(std::size_t n_motors, double duration_s) {
  auto sim_motors = dm::preset_motor_list("openarm");
  sim_motors.resize(n_motors);
  const std::string url = next_bus_url();
  auto sim = start_sim(sim_motors, url);
  egomi::ErrorCounters errors;
  egomi::LoopMonitor loop("bench", 0.0, 0.0);
  motors::MotorChain chain(chain_for(sim_motors, url, 5000.0, 0.01), can::open_bus(url), errors, loop, nullptr);
  chain.start();
  RateResult r;
  if (!wait_active(chain, 5.0)) return r;
  chain.set_targets(hold_targets(n_motors));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // settle
  const clockid_t cpu = chain.control_thread_cpu_clock();
  const auto lost_of = [&] {
    for (const auto& [reason, n] : errors.snapshot()) {
      if (reason == "bench/lost_reply") return n;
    }
    return uint64_t{0};
  };
  const auto bus_busy_ns = [&] {
    int64_t busy = 0;
    sim->with_bank([&](dm::MotorBank& bank, int64_t) { busy = bank.timeline().busy_ns(); });
    return busy;
  };
  const int64_t busy0 = bus_busy_ns();
  const uint64_t c0 = chain.snapshot().cycle;
  const uint64_t l0 = lost_of();
  const int64_t cpu0 = thread_cpu_ns(cpu);
  const int64_t t0 = egomi::monotonic_ns();
  const int64_t end = t0 + egomi::s_to_ns(duration_s);
  while (egomi::monotonic_ns() < end) {
    chain.set_targets(hold_targets(n_motors));  // a command stream as from ik_svc
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  const uint64_t c1 = chain.snapshot().cycle;
  const int64_t cpu1 = thread_cpu_ns(cpu);
  const int64_t t1 = egomi::monotonic_ns();
  r.cycles = c1 - c0;
  r.bus_s_per_cycle = r.cycles > 0 ? egomi::ns_to_s(bus_busy_ns() - busy0) / static_cast<double>(r.cycles) : 0;
  r.lost = lost_of() - l0;
  r.rate_hz = static_cast<double>(r.cycles) / egomi::ns_to_s(t1 - t0);
  r.cpu_per_cycle_us = r.cycles > 0 ? 1e-3 * static_cast<double>(cpu1 - cpu0) / static_cast<double>(r.cycles) : 0;
  r.ok = r.cycles > 0;
  chain.stop();
  sim->stop();
  return r;
}

// The same traffic without the chain: n sends, then n receives, per cycle.
RateResult run_bare_transport(std::size_t n_motors, double duration_s) {
  auto sim_motors = dm::preset_motor_list("openarm");
  sim_motors.resize(n_motors);
  const std::string url = next_bus_url();
  auto sim = start_sim(sim_motors, url);
  auto bus = can::open_bus(url);
  std::vector<can::CanFilter> filters;
  for (const auto& m : sim_motors) filters.push_back({m.master_id, can::kStandardIdMask, false});
  bus->set_filters(filters);
  // Enable every motor first so that replies are real MIT feedback.
  for (const auto& m : sim_motors) bus->send(can::make_frame(m.id, dm::encode_special(dm::Special::kEnable)));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  can::CanFrame f;
  while (bus->receive(&f, 0) == can::RecvStatus::kFrame) {
  }
  RateResult r;
  std::atomic<bool> done{false};
  std::thread worker([&] {
    const dm::Payload payload = dm::encode_mit(dm::damping_command(1.0), dm::model_limits(dm::MotorModel::kDM4310));
    clockid_t cpu{};
    pthread_getcpuclockid(pthread_self(), &cpu);
    const int64_t cpu0 = thread_cpu_ns(cpu);
    const int64_t t0 = egomi::monotonic_ns();
    const int64_t end = t0 + egomi::s_to_ns(duration_s);
    while (egomi::monotonic_ns() < end) {
      for (const auto& m : sim_motors) bus->send(can::make_frame(m.id, payload));
      std::size_t got = 0;
      const int64_t deadline = egomi::monotonic_ns() + 10'000'000;
      can::CanFrame g;
      while (got < n_motors && bus->receive(&g, deadline) == can::RecvStatus::kFrame) ++got;
      r.lost += n_motors - got;
      ++r.cycles;
    }
    const int64_t t1 = egomi::monotonic_ns();
    r.rate_hz = static_cast<double>(r.cycles) / egomi::ns_to_s(t1 - t0);
    r.cpu_per_cycle_us = 1e-3 * static_cast<double>(thread_cpu_ns(cpu) - cpu0) / static_cast<double>(r.cycles);
    done = true;
  });
  worker.join();
  r.ok = done && r.cycles > 0;
  sim->stop();
  return r;
}

// A bus with no transport under it, for the driver's own CPU: every MIT command frame to
// motor id 1..n is answered at once by a feedback frame on id + 0x10 from a queue in memory.
// It stands in for the wire only (the chain above it is the real one), so that the chain's
// CPU per cycle is measured without the kernel's socket work.
class InstantBus final : public can::CanBus {
 public:
  explicit InstantBus(std::size_t n) : n_(n) {}
  bool send(const can::CanFrame& frame) override {
    if (frame.id == dm::kRegisterId) {
      const auto request = dm::decode_register(frame.payload());
      if (!request) return true;
      dm::RegisterMessage reply = *request;
      const auto limits = dm::model_limits(dm::MotorModel::kDM4310);
      if (request->op == dm::RegisterOp::kRead) {
        reply.raw = request->rid == 21   ? dm::float_bits(static_cast<float>(limits.pmax_rad))
                    : request->rid == 22 ? dm::float_bits(static_cast<float>(limits.vmax_rad_s))
                    : request->rid == 23 ? dm::float_bits(static_cast<float>(limits.tmax_Nm))
                    : request->rid == 10 ? 1u
                                         : 0u;
      }
      queue_.push_back(can::make_frame(request->motor_id + 0x10u, dm::encode_register(reply)));
      return true;
    }
    if (frame.id >= 1 && frame.id <= n_) {
      dm::Feedback fb;
      fb.state = static_cast<uint8_t>(dm::MotorState::kEnabled);
      fb.id_nibble = static_cast<uint8_t>(frame.id & 0xF);
      fb.temp_mosfet_C = 30;
      fb.temp_rotor_C = 30;
      queue_.push_back(can::make_frame(frame.id + 0x10u, dm::encode_feedback(fb, dm::model_limits(dm::MotorModel::kDM4310))));
    }
    return true;
  }
  can::RecvStatus receive(can::CanFrame* frame, int64_t) override {
    if (queue_.empty()) return can::RecvStatus::kTimeout;
    *frame = queue_.front();
    queue_.pop_front();
    return can::RecvStatus::kFrame;
  }
  bool set_filters(std::span<const can::CanFilter>) override { return true; }
  int fd() const override { return -1; }
  const std::string& name() const override { return name_; }

 private:
  std::size_t n_;
  std::deque<can::CanFrame> queue_;
  std::string name_ = "instant";
};

// The chain's own CPU per cycle on the instant bus, next to a bare loop doing only the
// encode, send, receive and decode of the same frames.
struct LogicCpuResult {
  double chain_us = 0.0;
  double bare_us = 0.0;
  bool ok = false;
};

LogicCpuResult run_logic_cpu(std::size_t n, double duration_s) {
  LogicCpuResult r;
  std::vector<dm::MotorConfig> sim(n);
  for (std::size_t i = 0; i < n; ++i) {
    sim[i].id = static_cast<uint16_t>(i + 1);
    sim[i].master_id = static_cast<uint16_t>(i + 1 + 0x10);
    sim[i].model = dm::MotorModel::kDM4310;
  }
  egomi::ErrorCounters errors;
  egomi::LoopMonitor loop("bench", 0.0, 0.0);
  motors::MotorChain chain(chain_for(sim, "instant", 5000.0, 0.0001), std::make_unique<InstantBus>(n), errors,
                           loop, nullptr);
  chain.start();
  if (!wait_active(chain, 5.0)) return r;
  chain.set_targets(hold_targets(n));
  const clockid_t cpu = chain.control_thread_cpu_clock();
  const uint64_t c0 = chain.snapshot().cycle;
  const int64_t cpu0 = thread_cpu_ns(cpu);
  const int64_t end = egomi::monotonic_ns() + egomi::s_to_ns(duration_s);
  while (egomi::monotonic_ns() < end) {
    motors::JointTargets t = hold_targets(n);
    t.position_rad.fill(0.1);
    chain.set_targets(t);
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  const int64_t cpu1 = thread_cpu_ns(cpu);
  const uint64_t cycles = chain.snapshot().cycle - c0;
  chain.stop();
  r.chain_us = cycles > 0 ? 1e-3 * static_cast<double>(cpu1 - cpu0) / static_cast<double>(cycles) : 0.0;
  // The bare loop at the same rate on the same bus: sleep to the next period (absolute
  // time, as the chain does), encode, send, receive, decode; nothing else.
  std::thread bare([&] {
    InstantBus bus(n);
    const auto limits = dm::model_limits(dm::MotorModel::kDM4310);
    clockid_t self{};
    pthread_getcpuclockid(pthread_self(), &self);
    const int64_t period_ns = egomi::s_to_ns(1.0 / 5000.0);
    double sink = 0.0;
    uint64_t iterations = 0;
    const int64_t b0 = thread_cpu_ns(self);
    int64_t next = egomi::monotonic_ns();
    const int64_t stop_at = next + egomi::s_to_ns(duration_s);
    while (next < stop_at) {
      next += period_ns;
      egomi::sleep_until_monotonic_ns(next);
      for (std::size_t i = 0; i < n; ++i) {
        bus.send(can::make_frame(static_cast<uint32_t>(i + 1), dm::encode_mit(dm::damping_command(1.0), limits)));
      }
      can::CanFrame f;
      while (bus.receive(&f, 0) == can::RecvStatus::kFrame) {
        sink += dm::decode_feedback(std::span<const uint8_t, 8>(f.data.data(), 8), limits).position_rad;
      }
      ++iterations;
    }
    r.bare_us = 1e-3 * static_cast<double>(thread_cpu_ns(self) - b0) / static_cast<double>(iterations) + 0.0 * sink;
  });
  bare.join();
  r.ok = cycles > 0;
  return r;
}

struct LatencyResult {
  std::vector<double> command_to_frame_ms;
  std::vector<double> bus_one_way_ms;
};

LatencyResult run_latency(int samples) {
  auto sim_motors = dm::preset_motor_list("yam");
  const std::string url = next_bus_url();
  auto sim = start_sim(sim_motors, url);
  egomi::ErrorCounters errors;
  egomi::LoopMonitor loop("bench", 250.0, 1.0);
  const double rate_hz = 250.0;
  motors::MotorChain chain(chain_for(sim_motors, url, rate_hz, 0.003), can::open_bus(url), errors, loop, nullptr);
  chain.start();
  LatencyResult r;
  if (!wait_active(chain, 5.0)) return r;
  // The sniffer: the first frame to motor 1 with the kp raw value we are waiting for.
  auto sniffer = can::open_bus(url);
  sniffer->set_filters(std::vector<can::CanFilter>{{1, can::kStandardIdMask, false}, {0x7F0, can::kStandardIdMask, false}});
  std::atomic<uint32_t> wanted_kp_raw{0xFFFF};
  std::atomic<int64_t> seen_ns{0};
  std::atomic<int64_t> probe_seen_ns{0};
  std::atomic<bool> stop{false};
  std::thread sniff([&] {
    can::CanFrame f;
    while (!stop) {
      if (sniffer->receive(&f, egomi::monotonic_ns() + 20'000'000) != can::RecvStatus::kFrame) continue;
      const int64_t now = egomi::monotonic_ns();
      if (f.id == 0x7F0) {
        probe_seen_ns = now;
        continue;
      }
      const uint32_t kp_raw = (static_cast<uint32_t>(f.data[3] & 0xF) << 8) | f.data[4];
      if (kp_raw == wanted_kp_raw && seen_ns == 0) seen_ns = now;
    }
  });
  auto probe = can::open_bus(url);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto limits = chain.snapshot().motors[0].limits;
  for (int k = 0; k < samples; ++k) {
    const double kp = (k % 2 == 0) ? 30.0 : 15.0;
    motors::JointTargets t = hold_targets(sim_motors.size());
    t.use_gains = true;
    t.kp_Nm_per_rad.fill(kp);
    t.kd_Nm_s_per_rad.fill(1.0);
    for (std::size_t i = 0; i < sim_motors.size(); ++i) t.position_rad[i] = chain.snapshot().motors[i].position_rad;
    const dm::MitCommand c{0, 0, kp, 0, 0};
    const dm::Payload p = dm::encode_mit(c, limits);
    seen_ns = 0;
    wanted_kp_raw = (static_cast<uint32_t>(p[3] & 0xF) << 8) | p[4];
    const int64_t t0 = egomi::monotonic_ns();
    chain.set_targets(t);
    while (seen_ns == 0 && egomi::monotonic_ns() - t0 < 100'000'000) std::this_thread::sleep_for(std::chrono::microseconds(50));
    if (seen_ns != 0) r.command_to_frame_ms.push_back(1e-6 * static_cast<double>(seen_ns - t0));
    // The transport's own one-way latency, measured the same way.
    probe_seen_ns = 0;
    const int64_t p0 = egomi::monotonic_ns();
    probe->send(can::make_frame(0x7F0, std::vector<uint8_t>(8, 0)));
    while (probe_seen_ns == 0 && egomi::monotonic_ns() - p0 < 100'000'000) std::this_thread::sleep_for(std::chrono::microseconds(20));
    if (probe_seen_ns != 0) r.bus_one_way_ms.push_back(1e-6 * static_cast<double>(probe_seen_ns - p0));
    // A random phase against the loop for the next sample.
    std::this_thread::sleep_for(std::chrono::microseconds(9000 + (k * 1237) % 4000));
  }
  stop = true;
  sniff.join();
  chain.stop();
  sim->stop();
  return r;
}

// E-stop to damping and command loss to damping (the delays the functional tests count in
// cycles, measured here in ms too): each repetition at a fresh phase against the loop.
struct ReactionResult {
  std::vector<double> estop_ms, estop_cycles;
  std::vector<double> loss_ms, loss_cycles;
};

ReactionResult run_reactions(int repetitions) {
  auto sim_motors = dm::preset_motor_list("yam");
  const std::string url = next_bus_url();
  auto sim = start_sim(sim_motors, url);
  egomi::ErrorCounters errors;
  egomi::LoopMonitor loop("bench", 250.0, 1.0);
  motors::ChainConfig config = chain_for(sim_motors, url, 250.0, 0.003);
  config.command_timeout_s = 0.1;  // as deployed
  const int64_t timeout_ns = egomi::s_to_ns(config.command_timeout_s);
  motors::MotorChain chain(config, can::open_bus(url), errors, loop, nullptr);
  chain.start();
  ReactionResult r;
  if (!wait_active(chain, 5.0)) return r;
  // Every MIT frame to motor 1 with the chain's send stamp (CLOCK_REALTIME in the datagram).
  struct Frame {
    int64_t sent_real_ns;
    bool damping;
  };
  auto sniffer = can::open_bus(url);
  sniffer->set_filters(std::vector<can::CanFilter>{{1, can::kStandardIdMask, false}});
  std::mutex mutex;
  std::vector<Frame> frames;
  std::atomic<bool> stop{false};
  std::thread sniff([&] {
    can::CanFrame f;
    while (!stop) {
      if (sniffer->receive(&f, egomi::monotonic_ns() + 20'000'000) != can::RecvStatus::kFrame) continue;
      if (f.id != 1 || f.len != 8 || dm::decode_special(f.payload())) continue;
      const uint32_t kp_raw = (static_cast<uint32_t>(f.data[3] & 0xF) << 8) | f.data[4];
      const std::lock_guard lock(mutex);
      frames.push_back({f.stamp_ns, kp_raw == 0});
    }
  });
  // The first damping frame sent after t_real_ns and the position-control frames before it.
  const auto damped_after = [&](int64_t t_real_ns, double* ms, double* cycles) {
    const int64_t end = egomi::monotonic_ns() + egomi::s_to_ns(1.0);
    while (egomi::monotonic_ns() < end) {
      {
        const std::lock_guard lock(mutex);
        std::size_t controlled = 0;
        for (const auto& f : frames) {
          if (f.sent_real_ns <= t_real_ns) continue;
          if (!f.damping) {
            ++controlled;
            continue;
          }
          *ms = 1e-6 * static_cast<double>(f.sent_real_ns - t_real_ns);
          *cycles = static_cast<double>(controlled);
          return true;
        }
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return false;
  };
  const auto controlled_after = [&](int64_t t_real_ns) {
    const std::lock_guard lock(mutex);
    return std::any_of(frames.begin(), frames.end(), [&](const Frame& f) { return f.sent_real_ns > t_real_ns && !f.damping; });
  };
  motors::JointTargets t = hold_targets(sim_motors.size());
  for (int k = 0; k < repetitions; ++k) {
    // Tracking: a few commands at 25 Hz (the first after a release or a timeout re-arms).
    const int64_t tracking_since = egomi::realtime_ns();
    for (int c = 0; c < 3 || !controlled_after(tracking_since); ++c) {
      chain.set_targets(t);
      std::this_thread::sleep_for(std::chrono::microseconds(40000 - (k * 1237) % 4000));
      if (c > 25) break;
    }
    double ms = 0, cycles = 0;
    if (k % 2 == 0) {
      // E-stop while tracking (the commands would stay fresh for 0.1 s).
      chain.set_targets(t);
      std::this_thread::sleep_for(std::chrono::microseconds(5000 + (k * 1237) % 4000));
      const int64_t engaged_ns = egomi::realtime_ns();
      chain.set_estop(true);
      if (damped_after(engaged_ns, &ms, &cycles)) {
        r.estop_ms.push_back(ms);
        r.estop_cycles.push_back(cycles);
      }
      chain.set_estop(false);
    } else {
      // Command loss: the last command, then silence; counted from when its timeout ran out.
      chain.set_targets(t);
      const int64_t timeout_at_ns = egomi::realtime_ns() + timeout_ns;
      if (damped_after(timeout_at_ns, &ms, &cycles)) {
        r.loss_ms.push_back(ms);
        r.loss_cycles.push_back(cycles);
      }
    }
    {
      const std::lock_guard lock(mutex);
      frames.clear();
    }
  }
  stop = true;
  sniff.join();
  chain.stop();
  sim->stop();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Benchmark can: DM motor chain loop rate, CPU and latency on the simulated bus", "can");
  egomi::bench::BenchOptions options;
  egomi::bench::add_bench_options(app, options);
  CLI11_PARSE(app, argc, argv);
  const double duration_s = options.quick ? 1.0 : 5.0;
  const int samples = options.quick ? 20 : 200;

  const can::CanFrame eight = can::make_frame(1, std::vector<uint8_t>(8, 0x55));
  const double frame_us = 1e-3 * static_cast<double>(dm::frame_time_ns(eight, 1'000'000, dm::BitTiming::kExact));
  BenchReport report("can");
  bool ok = true;
  for (std::size_t n : {7u, 8u}) {
    const RateResult r = run_rate(n, duration_s);
    ok = ok && r.ok;
    // The budget: the bus time the simulator's bit timing gave each cycle's 2n frames,
    // measured on its timeline over the same run (exact stuffing of the actual frames).
    const double budget_hz = r.bus_s_per_cycle > 0 ? 1.0 / r.bus_s_per_cycle : 0.0;
    const std::string name = std::to_string(n) + " motors, 1 Mbit/s, flat out";
    BenchRow row = BenchRow::measured(name, "loop_rate_hz", r.rate_hz, "Hz")
                       .against("bus budget: 2 x " + std::to_string(n) + " frames, " +
                                    std::to_string(1e6 * r.bus_s_per_cycle).substr(0, 6) + " us of bus time",
                                budget_hz);
    row.ratio = budget_hz > 0 ? r.rate_hz / budget_hz : 0.0;
    report.add(row.with_target(">= 90 % of the bus budget", r.rate_hz >= 0.9 * budget_hz));
    report.add(BenchRow::measured(name, "lost_replies_per_1000_cycles",
                                  r.cycles ? 1000.0 * static_cast<double>(r.lost) / static_cast<double>(r.cycles) : 0,
                                  "count"));
    if (n == 8) {
      const RateResult bare = run_bare_transport(n, duration_s);
      ok = ok && bare.ok;
      // With the userspace bus under it: its syscalls and msgpack dominate (informative).
      BenchRow total = BenchRow::measured(name, "cpu_per_cycle_us_with_udp_bus", r.cpu_per_cycle_us, "us")
                           .against("bare userspace-bus loop, same frames", bare.cpu_per_cycle_us);
      total.ratio = bare.cpu_per_cycle_us > 0 ? r.cpu_per_cycle_us / bare.cpu_per_cycle_us : 0.0;
      report.add(total);
      report.add(BenchRow::measured("bare userspace-bus loop, 8 motors", "loop_rate_hz", bare.rate_hz, "Hz"));
      const LogicCpuResult logic = run_logic_cpu(n, duration_s);
      ok = ok && logic.ok;
      BenchRow own = BenchRow::measured("8 motors, instant bus (no transport)", "driver_cpu_per_cycle_us",
                                        logic.chain_us, "us")
                         .against("bare periodic loop: sleep, encode, send, receive, decode", logic.bare_us);
      own.ratio = logic.bare_us > 0 ? logic.chain_us / logic.bare_us : 0.0;
      report.add(own.with_target("<= 20 us", logic.chain_us <= 20.0));
      // What the chain adds to a periodic loop that only moves the same frames: the periodic
      // wake-up itself costs this VM about 20 us of CPU per period (the bare loop's figure).
      const double own_logic_us = std::max(0.0, logic.chain_us - logic.bare_us);
      report.add(BenchRow::measured("8 motors, instant bus (no transport)", "chain_logic_cpu_per_cycle_us",
                                    own_logic_us, "us")
                     .with_target("<= 20 us", own_logic_us <= 20.0));
    }
  }
  const LatencyResult lat = run_latency(samples);
  ok = ok && !lat.command_to_frame_ms.empty() && !lat.bus_one_way_ms.empty();
  const double period_ms = 1e3 / 250.0;
  const double one_way_ms = percentile(lat.bus_one_way_ms, 0.5);
  report.add(BenchRow::measured("command to frame, 6 motors at 250 Hz", "latency_p50_ms",
                                percentile(lat.command_to_frame_ms, 0.5), "ms")
                 .against("half a period + bus one-way p50", period_ms / 2 + one_way_ms));
  const double p99 = percentile(lat.command_to_frame_ms, 0.99);
  report.add(BenchRow::measured("command to frame, 6 motors at 250 Hz", "latency_p99_ms", p99, "ms")
                 .against("one period + bus one-way p50", period_ms + one_way_ms)
                 .with_target("<= one period + 1 ms", p99 <= period_ms + 1.0));
  // Each repetition alternates e-stop and command loss: 2 x 20 in a full run, 2 x 3 quick.
  const ReactionResult reactions = run_reactions(options.quick ? 6 : 40);
  ok = ok && !reactions.estop_ms.empty() && !reactions.loss_ms.empty();
  for (const auto& [name, ms, cycles] :
       {std::tuple{"e-stop to damping, 6 motors at 250 Hz", &reactions.estop_ms, &reactions.estop_cycles},
        std::tuple{"command loss to damping, 6 motors at 250 Hz", &reactions.loss_ms, &reactions.loss_cycles}}) {
    report.add(BenchRow::measured(name, "latency_p50_ms", percentile(*ms, 0.5), "ms")
                   .against("half a period + bus one-way p50", period_ms / 2 + one_way_ms));
    report.add(BenchRow::measured(name, "latency_p99_ms", percentile(*ms, 0.99), "ms")
                   .against("one period + bus one-way p50", period_ms + one_way_ms));
    report.add(BenchRow::measured(name, "position_control_cycles_p50", percentile(*cycles, 0.5), "cycles"));
    const double worst = percentile(*cycles, 1.0);
    report.add(BenchRow::measured(name, "position_control_cycles_max", worst, "cycles")
                   .with_target("<= 1 (the cycle in flight)", worst <= 1.0));
    report.add(BenchRow::measured(name, "repetitions", static_cast<double>(ms->size()), "count"));
  }
  report.add(BenchRow::measured("bus one-way (userspace bus)", "latency_p50_ms", one_way_ms, "ms"));
  report.add(BenchRow::measured("8-byte classic frame at 1 Mbit/s", "frame_time_us", frame_us, "us"));
  report.print_table();
  if (!options.json_path.empty()) report.write_json(options.json_path);
  if (!ok) std::fprintf(stderr, "can: a case produced no data\n");
  return ok ? 0 : 1;
}
