// egomi_neck_driver as a real process over real DDS, on simulated DM motors (SimBusRunner in
// this test) over the userspace CAN bus: a command on joints/neck/command moves the motors and
// the measured joints come back on joints/neck/state; a NaN command is rejected and counted on
// health; the e-stop topic damps every motor; an injected motor fault holds ERROR until
// `egomi_motor_reset`; SIGTERM damps, then disables the motors, and the process exits 0. With
// a home configured and the motors elsewhere, the driver reports INACTIVE with "homing neck:
// ... rad to go" on health and publishes the joints while homing, counts commands meanwhile,
// and is ACTIVE once home.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <mutex>

#include "egomi_msgs/EStop.h"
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

constexpr std::array<double, 6> kPose = {0.3, 0.6, 0.5, -0.2, 0.4, -0.3};

// The neck of yam_chain(); with `home` (one value per joint) a home_rad on every joint and
// `chain_keys` added to the chain.
std::string neck_config_yaml(const std::string& bus, const std::vector<double>& home = {},
                             const std::string& chain_keys = "") {
  std::string y = "neck_driver:\n  chains:\n    neck:\n      bus: \"" + bus + "\"\n" + chain_keys +
                  "      joints:\n";
  const ChainConfig c = yam_chain(bus);
  for (std::size_t i = 0; i < c.motors.size(); ++i) {
    const auto& m = c.motors[i];
    y += "        - {name: " + m.joint + ", id: " + std::to_string(m.id) + ", model: " +
         std::string(dm::model_name(m.model)) + ", min_rad: " + std::to_string(m.min_rad) +
         ", max_rad: " + std::to_string(m.max_rad) + ", kp_Nm_per_rad: " + std::to_string(m.kp_Nm_per_rad) +
         ", kd_Nm_s_per_rad: " + std::to_string(m.kd_Nm_s_per_rad) + ", max_velocity_rad_s: 3.0" +
         (home.empty() ? std::string() : ", home_rad: " + std::to_string(home[i])) + "}\n";
  }
  return y;
}

class NeckDriverDds : public ::testing::Test {
 protected:
  // The simulated motors and the driver's config; a derived fixture changes them.
  virtual std::vector<dm::MotorConfig> sim_motors() const { return dm::preset_motor_list("yam"); }
  virtual std::string config_yaml(const std::string& bus) const { return neck_config_yaml(bus); }

  void SetUp() override {
    bus_ = unique_bus_url();
    dm::SimRunnerOptions o;
    o.bus_url = bus_;
    o.bank.motors = sim_motors();
    sim_ = std::make_unique<dm::SimBusRunner>(o);
    sim_->start();
    config_ = "/tmp/egomi-neck-dds-" + std::to_string(getpid()) + ".yaml";
    std::ofstream(config_) << config_yaml(bus_);
    participant_ = dds::Participant::create(egomi::testing::localhost_options(domain_.id(), "neck_test"));
    state_reader_ = std::make_unique<dds::Reader<msg::JointState>>(
        participant_, dds::topics::joint_state("neck"), dds::QosProfile::kSensor,
        [this](const msg::JointState& s, const dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          state_ = s;
          ++states_;
        });
    health_reader_ = std::make_unique<dds::Reader<msg::Health>>(
        participant_, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
        [this](const msg::Health& h, const dds::SampleMeta&) {
          if (h.service() != "neck_driver") return;
          std::lock_guard lock(mutex_);
          health_ = h;
        });
    command_writer_ = std::make_unique<dds::Writer<msg::JointCommand>>(
        participant_, dds::topics::joint_command("neck"), dds::QosProfile::kCommand);
    estop_writer_ = std::make_unique<dds::Writer<msg::EStop>>(participant_, std::string(dds::topics::kEStop),
                                                              dds::QosProfile::kLatched);
    driver_ = std::make_unique<Process>(egomi::testing::project_binary("egomi_neck_driver"),
                                        std::vector<std::string>{"--domain", domain_.str(), "--config", config_});
  }

  void TearDown() override {
    if (driver_) {
      EXPECT_EQ(driver_->terminate(10.0), std::optional<int>(0)) << driver_->stderr_text();
    }
    driver_.reset();
    command_writer_.reset();
    estop_writer_.reset();
    state_reader_.reset();
    health_reader_.reset();
    participant_.reset();
    sim_->stop();
    std::remove(config_.c_str());
    EXPECT_EQ(shm_.added(), std::vector<std::string>{});
  }

  bool state_is(const std::function<bool(const msg::JointState&)>& p, double timeout_s) {
    return wait_until([&] {
      std::lock_guard lock(mutex_);
      return states_ > 0 && p(state_);
    }, timeout_s);
  }
  bool driver_state_is(msg::LifecycleState l, double timeout_s) {
    return state_is([l](const msg::JointState& s) { return s.driver_state() == l; }, timeout_s);
  }
  uint64_t health_count(const std::string& reason) {
    std::lock_guard lock(mutex_);
    for (const auto& e : health_.errors()) {
      if (e.reason() == reason) return e.count();
    }
    return 0;
  }
  void send(const std::array<double, 6>& q) {
    msg::JointCommand c;
    c.stamp_ns(realtime_ns());
    c.seq(seq_++);
    c.count(6);
    for (std::size_t i = 0; i < 6; ++i) c.position_rad()[i] = q[i];
    command_writer_->write(c);
  }
  // Sends q at 25 Hz until pred() or timeout_s.
  bool command_until(const std::array<double, 6>& q, const std::function<bool()>& pred, double timeout_s) {
    const int64_t end = monotonic_ns() + s_to_ns(timeout_s);
    while (monotonic_ns() < end) {
      send(q);
      if (wait_until(pred, 0.04)) return true;
    }
    return false;
  }
  bool sim_at(const std::array<double, 6>& q, double tol_rad) {
    const auto st = sim_->status();
    for (std::size_t i = 0; i < 6; ++i) {
      if (std::abs(st[i].position_rad - q[i]) > tol_rad) return false;
    }
    return true;
  }
  bool sim_all_damped(uint16_t skip = 0) {
    for (const auto& s : sim_->status()) {
      if (s.id != skip && (s.command.kp_Nm_per_rad != 0.0 || s.command.kd_Nm_s_per_rad <= 0.0)) return false;
    }
    return true;
  }
  void estop(bool engaged) {
    msg::EStop e;
    e.stamp_ns(realtime_ns());
    e.engaged(engaged);
    e.source("neck_test");
    e.reason("test");
    estop_writer_->write(e);
  }

  const ShmSnapshot shm_;
  const DomainLease domain_;
  std::string bus_;
  std::string config_;
  std::unique_ptr<dm::SimBusRunner> sim_;
  std::shared_ptr<dds::Participant> participant_;
  std::mutex mutex_;
  msg::JointState state_;
  uint64_t states_ = 0;
  msg::Health health_;
  std::unique_ptr<dds::Reader<msg::JointState>> state_reader_;
  std::unique_ptr<dds::Reader<msg::Health>> health_reader_;
  std::unique_ptr<dds::Writer<msg::JointCommand>> command_writer_;
  std::unique_ptr<dds::Writer<msg::EStop>> estop_writer_;
  std::unique_ptr<Process> driver_;
  uint32_t seq_ = 0;
};

TEST_F(NeckDriverDds, ACommandMovesTheMotorsAndTheStateComesBack) {
  ASSERT_TRUE(driver_state_is(msg::LIFECYCLE_ACTIVE, 10.0)) << driver_->stderr_text();
  ASSERT_TRUE(command_writer_->wait_for_readers(1, 5.0));
  ASSERT_TRUE(command_until(kPose, [&] { return sim_at(kPose, 0.02); }, 4.0)) << driver_->stderr_text();
  ASSERT_TRUE(state_is([](const msg::JointState& s) {
    if (s.count() != 6) return false;
    for (std::size_t i = 0; i < 6; ++i) {
      if (std::abs(s.position_rad()[i] - kPose[i]) > 0.03) return false;
    }
    return true;
  }, 2.0));
  std::lock_guard lock(mutex_);
  EXPECT_GT(state_.stamp_ns(), 0);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(state_.motor_state()[i], static_cast<uint8_t>(dm::MotorState::kEnabled));
    EXPECT_GE(state_.temperature_rotor_C()[i], 20.0F);
  }
}

TEST_F(NeckDriverDds, ANanCommandIsRejectedAndCountedOnHealth) {
  ASSERT_TRUE(driver_state_is(msg::LIFECYCLE_ACTIVE, 10.0)) << driver_->stderr_text();
  ASSERT_TRUE(command_writer_->wait_for_readers(1, 5.0));
  std::array<double, 6> bad = kPose;
  bad[4] = std::nan("");
  send(bad);
  ASSERT_TRUE(wait_until([&] { return health_count("neck/target_not_finite") == 1; }, 5.0));
  EXPECT_TRUE(sim_all_damped()) << "a rejected command moved a motor";
  EXPECT_TRUE(driver_->running());
}

TEST_F(NeckDriverDds, TheEStopTopicDampsEveryMotor) {
  ASSERT_TRUE(driver_state_is(msg::LIFECYCLE_ACTIVE, 10.0)) << driver_->stderr_text();
  ASSERT_TRUE(command_writer_->wait_for_readers(1, 5.0));
  ASSERT_TRUE(command_until(kPose, [&] { return !sim_all_damped(); }, 3.0));
  estop(true);
  ASSERT_TRUE(command_until(kPose, [&] { return sim_all_damped(); }, 1.0)) << "still tracking under e-stop";
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard lock(mutex_);
    return health_.message().to_string().find("e-stop") != std::string::npos;
  }, 3.0));
  estop(false);
  EXPECT_TRUE(command_until(kPose, [&] { return !sim_all_damped(); }, 2.0)) << "no tracking after release";
}

TEST_F(NeckDriverDds, AMotorFaultHoldsErrorUntilMotorReset) {
  ASSERT_TRUE(driver_state_is(msg::LIFECYCLE_ACTIVE, 10.0)) << driver_->stderr_text();
  ASSERT_TRUE(sim_->inject_fault(5, dm::MotorState::kCoilOverTemperature));
  ASSERT_TRUE(driver_state_is(msg::LIFECYCLE_ERROR, 2.0));
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard lock(mutex_);
    return health_.state() == msg::LIFECYCLE_ERROR &&
           health_.message().to_string().find("over") != std::string::npos;
  }, 3.0)) << health_.message().to_string();
  EXPECT_TRUE(sim_all_damped(5));
  sim_->clear_injections();
  EXPECT_FALSE(driver_state_is(msg::LIFECYCLE_ACTIVE, 0.5)) << "re-enabled on its own";
  Process reset(egomi::testing::project_binary("egomi_motor_reset"),
                {"--domain", domain_.str(), "--group", "neck", "--timeout-s", "10"});
  ASSERT_EQ(reset.wait_exit(15.0), std::optional<int>(0)) << reset.stderr_text();
  EXPECT_TRUE(driver_state_is(msg::LIFECYCLE_ACTIVE, 1.0));
  EXPECT_TRUE(command_until(kPose, [&] { return sim_at(kPose, 0.05); }, 4.0));
}

TEST_F(NeckDriverDds, SigtermDampsThenDisablesTheMotors) {
  ASSERT_TRUE(driver_state_is(msg::LIFECYCLE_ACTIVE, 10.0)) << driver_->stderr_text();
  ASSERT_TRUE(command_writer_->wait_for_readers(1, 5.0));
  ASSERT_TRUE(command_until(kPose, [&] { return !sim_all_damped(); }, 3.0));
  EXPECT_EQ(driver_->terminate(10.0), std::optional<int>(0)) << driver_->stderr_text();
  driver_.reset();
  for (const auto& s : sim_->status()) EXPECT_EQ(s.state, static_cast<uint8_t>(dm::MotorState::kDisabled)) << s.id;
}

// The neck starts away from its home (the nominal posture), as a real one would after power-up.
constexpr std::array<double, 6> kHome = {0.0, 2.2, 0.9, -0.271, 0.0, 0.0};
constexpr std::array<double, 6> kStart = {0.2, 0.5, 0.4, 0.2, -0.3, 0.3};

class NeckDriverHomingDds : public NeckDriverDds {
 protected:
  std::vector<dm::MotorConfig> sim_motors() const override {
    auto motors = dm::preset_motor_list("yam");
    for (std::size_t i = 0; i < 6; ++i) motors[i].initial_position_rad = kStart[i];
    return motors;
  }
  // The shipped 0.3 rad/s: about 6 s to go 1.7 rad, long enough to see several health messages.
  std::string config_yaml(const std::string& bus) const override {
    return neck_config_yaml(bus, std::vector<double>(kHome.begin(), kHome.end()),
                            "      homing_velocity_rad_s: 0.3\n");
  }
  std::string health_message() {
    std::lock_guard lock(mutex_);
    return health_.message().to_string();
  }
  msg::LifecycleState health_state() {
    std::lock_guard lock(mutex_);
    return health_.state();
  }
};

TEST_F(NeckDriverHomingDds, InactiveWhileHomingSayingHowFarThenActiveAtHome) {
  // While homing: INACTIVE on health with the distance to go, and on the state topic.
  ASSERT_TRUE(wait_until([&] {
    const std::string m = health_message();
    return health_state() == msg::LIFECYCLE_INACTIVE && m.find("homing neck: ") != std::string::npos &&
           m.find(" rad to go") != std::string::npos;
  }, 15.0)) << health_message() << "\n" << driver_->stderr_text();
  ASSERT_TRUE(state_is([](const msg::JointState& s) {
    return s.driver_state() == msg::LIFECYCLE_INACTIVE && s.count() == 6 &&
           s.position_rad()[1] > kStart[1] + 0.1;
  }, 10.0)) << "no joint state showing the neck on its way home";
  // A command meanwhile is ignored and counted.
  ASSERT_TRUE(command_writer_->wait_for_readers(1, 5.0));
  send(kStart);
  ASSERT_TRUE(wait_until([&] { return health_count("neck/command_while_homing") >= 1; }, 5.0));
  // Home: ACTIVE, the message gone, the joints there and held.
  ASSERT_TRUE(driver_state_is(msg::LIFECYCLE_ACTIVE, 30.0)) << health_message();
  EXPECT_TRUE(sim_at(kHome, 0.03));
  ASSERT_TRUE(wait_until(
      [&] { return health_state() == msg::LIFECYCLE_ACTIVE && health_message().empty(); }, 5.0))
      << health_message();
  EXPECT_FALSE(sim_all_damped());
  EXPECT_EQ(health_count("neck/command_timeout"), 0u);
  // Commands are applied from now on.
  EXPECT_TRUE(command_until(kPose, [&] { return sim_at(kPose, 0.03); }, 5.0));
}

}  // namespace
}  // namespace egomi::motors::testing
