// egomi_arm_driver as a real process with its three buses (torso, arm_left, arm_right), each
// on its own simulated DM bus: every group comes up ACTIVE on its own state topic, a command
// to one arm moves that arm's motors only, and a fault on one bus stops that chain alone
// (the others keep tracking; health shows the process in ERROR).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <mutex>

#include "egomi_msgs/Health.h"
#include "egomi_msgs/Joints.h"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "services/dm/motor_spec.hpp"
#include "services/dm/sim_bus_runner.hpp"
#include "tests/integration/motors/chain_fixture.hpp"
#include "tests/support/process.hpp"

namespace egomi::motors::testing {
namespace {

using egomi::testing::DomainLease;
using egomi::testing::Process;
using egomi::testing::ShmSnapshot;
using egomi::testing::wait_until;

const char* const kGroups[] = {"torso", "arm_left", "arm_right"};

std::vector<dm::MotorConfig> motors_of(const std::string& group) {
  if (group == "torso") return dm::parse_motor_list("1:DM6248,2:DM6248,3:DM6248,4:DM6248,5:DM8009,6:DM8009");
  auto m = dm::preset_motor_list("openarm");
  m.resize(7);
  return m;
}

std::string chain_yaml(const std::string& group, const std::string& bus) {
  std::string y = "    " + group + ":\n      bus: \"" + bus + "\"\n      joints:\n";
  for (const auto& m : motors_of(group)) {
    y += "        - {name: j" + std::to_string(m.id) + ", id: " + std::to_string(m.id) + ", model: " +
         std::string(dm::model_name(m.model)) +
         ", min_rad: -2.0, max_rad: 2.0, kp_Nm_per_rad: 30, kd_Nm_s_per_rad: 2, max_velocity_rad_s: 3.0}\n";
  }
  return y;
}

class ArmDriverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string yaml = "arm_driver:\n  chains:\n";
    for (const char* g : kGroups) {
      const std::string bus = unique_bus_url();
      dm::SimRunnerOptions o;
      o.bus_url = bus;
      o.bank.motors = motors_of(g);
      sims_[g] = std::make_unique<dm::SimBusRunner>(o);
      sims_[g]->start();
      yaml += chain_yaml(g, bus);
    }
    config_ = "/tmp/egomi-arm-dds-" + std::to_string(getpid()) + ".yaml";
    std::ofstream(config_) << yaml;
    participant_ = dds::Participant::create(egomi::testing::localhost_options(domain_.id(), "arm_test"));
    for (const char* g : kGroups) {
      const std::string group = g;
      readers_.push_back(std::make_unique<dds::Reader<msg::JointState>>(
          participant_, dds::topics::joint_state(group), dds::QosProfile::kSensor,
          [this, group](const msg::JointState& s, const dds::SampleMeta&) {
            std::lock_guard lock(mutex_);
            states_[group] = s.driver_state();
          }));
      writers_[group] = std::make_unique<dds::Writer<msg::JointCommand>>(
          participant_, dds::topics::joint_command(group), dds::QosProfile::kCommand);
    }
    health_reader_ = std::make_unique<dds::Reader<msg::Health>>(
        participant_, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
        [this](const msg::Health& h, const dds::SampleMeta&) {
          if (h.service() != "arm_driver") return;
          std::lock_guard lock(mutex_);
          health_state_ = h.state();
          health_loops_ = h.loops().size();
        });
    driver_ = std::make_unique<Process>(egomi::testing::project_binary("egomi_arm_driver"),
                                        std::vector<std::string>{"--domain", domain_.str(), "--config", config_});
  }

  void TearDown() override {
    if (driver_) {
      EXPECT_EQ(driver_->terminate(10.0), std::optional<int>(0)) << driver_->stderr_text();
    }
    driver_.reset();
    writers_.clear();
    readers_.clear();
    health_reader_.reset();
    participant_.reset();
    for (auto& [g, sim] : sims_) sim->stop();
    std::remove(config_.c_str());
    EXPECT_EQ(shm_.added(), std::vector<std::string>{});
  }

  bool group_is(const std::string& g, msg::LifecycleState l, double timeout_s) {
    return wait_until([&] {
      std::lock_guard lock(mutex_);
      auto it = states_.find(g);
      return it != states_.end() && it->second == l;
    }, timeout_s);
  }
  void send(const std::string& g, double q) {
    msg::JointCommand c;
    c.stamp_ns(realtime_ns());
    c.count(static_cast<uint8_t>(motors_of(g).size()));
    for (std::size_t i = 0; i < c.count(); ++i) c.position_rad()[i] = q;
    writers_[g]->write(c);
  }
  std::string positions(const std::string& g) {
    std::string out;
    for (const auto& s : sims_[g]->status()) out += std::to_string(s.position_rad) + " ";
    return out;
  }
  bool sim_at(const std::string& g, double q, double tol) {
    for (const auto& s : sims_[g]->status()) {
      if (std::abs(s.position_rad - q) > tol) return false;
    }
    return true;
  }

  const ShmSnapshot shm_;
  const DomainLease domain_;
  std::map<std::string, std::unique_ptr<dm::SimBusRunner>> sims_;
  std::string config_;
  std::shared_ptr<dds::Participant> participant_;
  std::mutex mutex_;
  std::map<std::string, msg::LifecycleState> states_;
  msg::LifecycleState health_state_ = msg::LIFECYCLE_UNCONFIGURED;
  std::size_t health_loops_ = 0;
  std::vector<std::unique_ptr<dds::Reader<msg::JointState>>> readers_;
  std::map<std::string, std::unique_ptr<dds::Writer<msg::JointCommand>>> writers_;
  std::unique_ptr<dds::Reader<msg::Health>> health_reader_;
  std::unique_ptr<Process> driver_;
};

TEST_F(ArmDriverDds, EachGroupRunsOnItsOwnBusAndOneFaultStopsOnlyItsChain) {
  for (const char* g : kGroups) ASSERT_TRUE(group_is(g, msg::LIFECYCLE_ACTIVE, 10.0)) << g << driver_->stderr_text();
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard lock(mutex_);
    return health_state_ == msg::LIFECYCLE_ACTIVE && health_loops_ == 3;
  }, 5.0));
  ASSERT_TRUE(writers_["arm_left"]->wait_for_readers(1, 5.0));
  // A command to the left arm moves the left arm only. (The others are damped: their
  // simulated motors, frictionless but for viscous friction, creep a few hundredths of a
  // radian under the protocol's rounding of 0 N·m; 0.1 rad tells them from following 0.5.)
  const int64_t end = monotonic_ns() + s_to_ns(4.0);
  while (!sim_at("arm_left", 0.5, 0.03) && monotonic_ns() < end) {
    send("arm_left", 0.5);
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  ASSERT_TRUE(sim_at("arm_left", 0.5, 0.03));
  EXPECT_TRUE(sim_at("arm_right", 0.0, 0.1)) << positions("arm_right");
  EXPECT_TRUE(sim_at("torso", 0.0, 0.1)) << positions("torso");
  // A fault on the right arm's bus: that chain errors, the others stay active.
  ASSERT_TRUE(sims_["arm_right"]->inject_fault(4, dm::MotorState::kOverload));
  ASSERT_TRUE(group_is("arm_right", msg::LIFECYCLE_ERROR, 2.0));
  EXPECT_TRUE(group_is("arm_left", msg::LIFECYCLE_ACTIVE, 0.5));
  EXPECT_TRUE(group_is("torso", msg::LIFECYCLE_ACTIVE, 0.5));
  EXPECT_TRUE(wait_until([&] {
    std::lock_guard lock(mutex_);
    return health_state_ == msg::LIFECYCLE_ERROR;
  }, 3.0));
}

}  // namespace
}  // namespace egomi::motors::testing
