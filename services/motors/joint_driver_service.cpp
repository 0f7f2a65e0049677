// JointDriverService: chains, topics, e-stop, reset and health (joint_driver_service.hpp).
#include "services/motors/joint_driver_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <deque>
#include <memory>

#include "egomi_msgs/EStop.h"
#include "egomi_msgs/Joints.h"
#include "egomi_msgs/Reset.h"
#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"
#include "services/dds/topics.hpp"
#include "services/motors/motor_chain.hpp"

namespace egomi::motors {

namespace {

constexpr double kHealthUpdatePeriod_s = 0.1;

msg::LifecycleState to_msg(ChainLifecycle l) {
  switch (l) {
    case ChainLifecycle::kConfigured: return msg::LIFECYCLE_CONFIGURED;
    case ChainLifecycle::kInactive: return msg::LIFECYCLE_INACTIVE;
    case ChainLifecycle::kActive: return msg::LIFECYCLE_ACTIVE;
    case ChainLifecycle::kError: return msg::LIFECYCLE_ERROR;
    case ChainLifecycle::kFinalized: return msg::LIFECYCLE_FINALIZED;
  }
  return msg::LIFECYCLE_ERROR;
}

// Error outranks everything; then the least far along the way to active.
int severity(ChainLifecycle l) {
  switch (l) {
    case ChainLifecycle::kError: return 4;
    case ChainLifecycle::kConfigured: return 3;
    case ChainLifecycle::kInactive: return 2;
    case ChainLifecycle::kFinalized: return 1;
    case ChainLifecycle::kActive: return 0;
  }
  return 4;
}

msg::JointState to_msg(const ChainSnapshot& s, uint32_t seq) {
  msg::JointState m;
  m.stamp_ns(s.stamp_ns != 0 ? s.stamp_ns : realtime_ns());
  m.seq(seq);
  m.driver_state(to_msg(s.lifecycle));
  m.count(static_cast<uint8_t>(s.count));
  for (std::size_t i = 0; i < s.count; ++i) {
    const auto& r = s.motors[i];
    m.position_rad()[i] = r.position_rad;
    m.velocity_rad_s()[i] = r.velocity_rad_s;
    m.effort_Nm()[i] = r.torque_Nm;
    m.temperature_mosfet_C()[i] = static_cast<float>(r.temp_mosfet_C);
    m.temperature_rotor_C()[i] = static_cast<float>(r.temp_rotor_C);
    m.motor_state()[i] = r.state;
  }
  return m;
}

JointTargets to_targets(const msg::JointCommand& c) {
  JointTargets t;
  t.count = c.count();  // a count other than the chain's is rejected by set_targets()
  const std::size_t n = std::min(t.count, kMaxMotorsPerChain);
  for (std::size_t i = 0; i < n; ++i) {
    t.position_rad[i] = c.position_rad()[i];
    t.effort_Nm[i] = c.effort_Nm()[i];
    t.kp_Nm_per_rad[i] = c.kp_Nm_per_rad()[i];
    t.kd_Nm_s_per_rad[i] = c.kd_Nm_s_per_rad()[i];
  }
  t.use_gains = c.use_gains();
  return t;
}

// One joint group at run time: its chain and its topics.
struct Group {
  std::unique_ptr<dds::Writer<msg::JointState>> state_writer;
  std::unique_ptr<MotorChain> chain;
  std::unique_ptr<dds::Reader<msg::JointCommand>> command_reader;
  uint32_t seq = 0;
};

}  // namespace

JointDriverService::JointDriverService(std::vector<std::string> required, std::vector<std::string> optional)
    : required_(std::move(required)), optional_(std::move(optional)) {}

void JointDriverService::configure(const config::Section& s) {
  estop_on_publisher_loss_ = s.get<bool>("estop_on_publisher_loss", estop_on_publisher_loss_);
  const config::Section chains = s.child("chains");
  for (const auto& name : chains.keys()) {
    const bool known = std::find(required_.begin(), required_.end(), name) != required_.end() ||
                       std::find(optional_.begin(), optional_.end(), name) != optional_.end();
    if (!known) continue;  // left unread: finish() names it with a suggestion
    chains_.push_back(read_chain_config(chains.child(name), name));
  }
  for (const auto& name : required_) {
    if (!chains.has(name)) chains.child(name);  // throws: the missing key, named
  }
}

int JointDriverService::run(dds::Node& node, ShutdownSignal& shutdown) {
  auto& errors = node.health().errors();
  auto& rejected_reset = errors.counter("reset_unknown_target");
  std::deque<Group> groups;
  for (const auto& config : chains_) {
    std::unique_ptr<can::CanBus> bus;
    try {
      bus = can::open_bus(config.bus_url);
    } catch (const std::exception& e) {
      spdlog::error("{}: cannot open its bus: {}", config.group, e.what());
      return 1;
    }
    Group& g = groups.emplace_back();
    g.state_writer = node.writer<msg::JointState>(dds::topics::joint_state(config.group), dds::QosProfile::kSensor);
    auto& write_failed = errors.counter(config.group + "/state_write_failed");
    auto& loop = node.health().add_loop(config.group, config.rate_hz, 1.0);
    g.chain = std::make_unique<MotorChain>(config, std::move(bus), errors, loop,
                                           [&g, &write_failed](const ChainSnapshot& s) {
                                             if (!g.state_writer->write(to_msg(s, g.seq++))) write_failed.increment();
                                           });
    MotorChain* chain = g.chain.get();
    g.command_reader = node.reader<msg::JointCommand>(
        dds::topics::joint_command(config.group), dds::QosProfile::kCommand,
        [chain](const msg::JointCommand& c, const dds::SampleMeta&) { chain->set_targets(to_targets(c)); });
    spdlog::info("{}: {} motors on {} at {} Hz", config.group, config.motors.size(), config.bus_url, config.rate_hz);
  }

  std::atomic<bool> estop_engaged{false};
  std::atomic<bool> estop_publisher_lost{false};
  const auto apply_estop = [&] {
    const bool engaged = estop_engaged || estop_publisher_lost;
    for (auto& g : groups) g.chain->set_estop(engaged);
  };
  std::atomic<int> estop_writers{0};
  dds::ReaderCallbacks estop_callbacks;
  estop_callbacks.on_matched = [&](int count) {
    const int before = estop_writers.exchange(count);
    if (estop_on_publisher_loss_ && before > 0 && count == 0) {
      spdlog::error("e-stop publisher lost: damping until an e-stop release arrives");
      estop_publisher_lost = true;
      apply_estop();
    }
  };
  auto estop_reader = node.reader<msg::EStop>(
      std::string(dds::topics::kEStop), dds::QosProfile::kLatched,
      [&](const msg::EStop& e, const dds::SampleMeta&) {
        spdlog::warn("e-stop {} by {}: {}", e.engaged() ? "engaged" : "released", e.source().to_string(),
                     e.reason().to_string());
        estop_engaged = e.engaged();
        if (!e.engaged()) estop_publisher_lost = false;
        apply_estop();
      },
      {}, estop_callbacks);
  auto reset_reader = node.reader<msg::DriverReset>(
      std::string(dds::topics::kReset), dds::QosProfile::kCommand,
      [&](const msg::DriverReset& r, const dds::SampleMeta&) {
        const std::string target = r.target().to_string();
        bool applied = false;
        for (auto& g : groups) {
          if (target == "all" || target == g.chain->config().group) {
            spdlog::warn("{}: reset requested by {}: {}", g.chain->config().group, r.source().to_string(),
                         r.reason().to_string());
            g.chain->request_reset();
            applied = true;
          }
        }
        if (!applied) rejected_reset.increment();
      });

  for (auto& g : groups) g.chain->start();
  node.ready();
  std::string last_message = "-";
  msg::LifecycleState last_state = msg::LIFECYCLE_UNCONFIGURED;
  while (!shutdown.wait_for(kHealthUpdatePeriod_s)) {
    // A homing chain is INACTIVE, so the service is ACTIVE only when every chain is at home
    // (or has none) and applies commands.
    ChainLifecycle worst = ChainLifecycle::kActive;
    std::string message;
    for (auto& g : groups) {
      const ChainSnapshot s = g.chain->snapshot();
      if (severity(s.lifecycle) > severity(worst)) worst = s.lifecycle;
      const std::string& group = g.chain->config().group;
      std::string m = s.message.empty() ? "" : group + ": " + s.message;
      if (s.estop) m = group + ": e-stop engaged: damping";
      else if (s.homing) m = fmt::format("homing {}: {:.2f} rad to go", group, s.home_remaining_rad);
      else if (s.command_timed_out) m = group + ": no command: damping";
      if (!m.empty()) message += std::string(message.empty() ? "" : "; ") + m;
    }
    if (to_msg(worst) != last_state) {
      node.health().set_state(to_msg(worst));
      last_state = to_msg(worst);
    }
    if (message != last_message) {
      node.health().set_message(message);
      last_message = message;
    }
  }
  spdlog::info("stopping: damping, then disabling every motor");
  for (auto& g : groups) g.chain->stop();
  node.health().set_state(msg::LIFECYCLE_FINALIZED);
  return 0;
}

}  // namespace egomi::motors
