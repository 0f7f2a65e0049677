// Homing of the motor chain against the simulated DM motors over the userspace CAN bus: from
// where the simulator starts the joints to home along a line no faster than the homing
// speed (judged on every cycle's setpoints, from the chain's own snapshots), INACTIVE until
// home, commands meanwhile ignored and counted and no command timeout; a joint outside its
// limits refuses homing (ERROR, only damping frames on the bus, nothing moves) until the joint
// is inside and a reset; a chain already at home is ACTIVE at once; an e-stop during homing
// damps and homing resumes from where the joints are. Time is counted in control cycles, never
// measured on the wall clock.
#include "tests/integration/motors/chain_fixture.hpp"

namespace egomi::motors::testing {
namespace {

using egomi::testing::wait_until;

// The neck's nominal posture (deploy/config/neck_driver.yaml's home_rad).
constexpr std::array<double, 6> kHome = {0.0, 2.2, 0.9, -0.271, 0.0, 0.0};
constexpr std::array<double, 6> kStart = {0.2, 0.5, 0.4, 0.2, -0.3, 0.3};
constexpr std::array<double, 6> kPose = {0.4, 0.8, 0.6, -0.3, 0.5, -0.4};
// Faster than the shipped 0.3 rad/s to keep the test short; the bound is what is checked.
constexpr double kHomingSpeed_rad_s = 0.8;
constexpr double kEpsilon_rad_s = 1e-6;

ChainConfig homing_chain(const std::array<double, 6>& home = kHome) {
  ChainConfig c = yam_chain(unique_bus_url());
  c.homing_velocity_rad_s = kHomingSpeed_rad_s;
  for (std::size_t i = 0; i < 6; ++i) c.motors[i].home_rad = home[i];
  return c;
}

std::vector<dm::MotorConfig> yam_motors_at(const std::array<double, 6>& q) {
  auto motors = dm::preset_motor_list("yam");
  for (std::size_t i = 0; i < 6; ++i) motors[i].initial_position_rad = q[i];
  return motors;
}

// Every snapshot the chain published, in order.
class Recorder {
 public:
  MotorChain::StateCallback callback() {
    return [this](const ChainSnapshot& s) {
      std::lock_guard lock(mutex_);
      snapshots_.push_back(s);
    };
  }
  std::vector<ChainSnapshot> snapshots() {
    std::lock_guard lock(mutex_);
    return snapshots_;
  }

 private:
  std::mutex mutex_;
  std::vector<ChainSnapshot> snapshots_;
};

double max_distance(const ChainSnapshot& s, const std::array<double, 6>& q) {
  double d = 0.0;
  for (std::size_t i = 0; i < 6; ++i) d = std::max(d, std::abs(s.motors[i].position_rad - q[i]));
  return d;
}

class ChainHomingOnSim : public ChainOnSim {
 protected:
  Recorder recorder_;
};

TEST_F(ChainHomingOnSim, HomesAlongALineNoFasterThanTheHomingSpeedIgnoringCommands) {
  const ChainConfig config = homing_chain();
  const double period_s = 1.0 / config.rate_hz;
  start(yam_motors_at(kStart), config, true, recorder_.callback());
  // A commander that keeps sending until the chain is ACTIVE: every one is ignored and counted.
  std::atomic<bool> commanding{true};
  std::atomic<uint64_t> ignored{0};
  std::thread commander([&] {
    while (commanding) {
      if (chain_->set_targets(targets(kPose)) == TargetResult::kIgnoredWhileHoming) ++ignored;
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
  });
  const bool active = lifecycle_is(ChainLifecycle::kActive, 30.0);
  commanding = false;
  commander.join();
  ASSERT_TRUE(active) << chain_->snapshot().message;
  EXPECT_GT(ignored.load(), 5u);
  EXPECT_EQ(count("command_while_homing"), ignored.load());
  EXPECT_EQ(count("command_timeout"), 0u) << "homing holds the joints: no command timeout";
  EXPECT_EQ(count("homing_refused"), 0u);

  const auto snaps = recorder_.snapshots();
  std::size_t first_active = snaps.size();
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    if (snaps[k].lifecycle == ChainLifecycle::kActive) {
      first_active = k;
      break;
    }
  }
  ASSERT_LT(first_active, snaps.size());
  const ChainSnapshot& arrived = snaps[first_active];
  EXPECT_TRUE(arrived.homed);
  EXPECT_FALSE(arrived.homing);
  EXPECT_LE(max_distance(arrived, kHome), config.home_tolerance_rad)
      << "ACTIVE before the joints were home";
  // Before: INACTIVE (or still CONFIGURED), not homed, homing once enabled.
  std::size_t moving_cycles = 0, compared = 0;
  double fastest_rad_s = 0.0;
  for (std::size_t k = 0; k < first_active; ++k) {
    const ChainSnapshot& s = snaps[k];
    ASSERT_NE(s.lifecycle, ChainLifecycle::kActive);
    ASSERT_NE(s.lifecycle, ChainLifecycle::kError) << s.message;
    ASSERT_FALSE(s.homed);
    if (s.lifecycle != ChainLifecycle::kInactive) continue;
    ASSERT_TRUE(s.homing);
    if (!s.damping) ++moving_cycles;
    if (k == 0 || snaps[k - 1].lifecycle != ChainLifecycle::kInactive ||
        s.cycle != snaps[k - 1].cycle + 1)
      continue;
    ++compared;
    for (std::size_t i = 0; i < 6; ++i) {
      const double step_rad_s =
          std::abs(s.setpoints[i].position_rad - snaps[k - 1].setpoints[i].position_rad) / period_s;
      fastest_rad_s =
          std::max({fastest_rad_s, step_rad_s, std::abs(s.setpoints[i].velocity_rad_s)});
    }
    // One line from the start: every joint the same fraction of its way (the start is the
    // measured position, within the feedback's resolution of kStart).
    if (!s.damping) {
      const double s1 = (s.setpoints[1].position_rad - kStart[1]) / (kHome[1] - kStart[1]);
      for (std::size_t i : {2u, 3u}) {
        EXPECT_NEAR((s.setpoints[i].position_rad - kStart[i]) / (kHome[i] - kStart[i]), s1, 0.01)
            << "joint " << i << " off the line at cycle " << s.cycle;
      }
    }
  }
  EXPECT_LE(fastest_rad_s, kHomingSpeed_rad_s + kEpsilon_rad_s);
  EXPECT_GT(fastest_rad_s, 0.9 * kHomingSpeed_rad_s) << "homing never reached its speed";
  // The farthest joint (neck_1, 1.7 rad) needs at least that many cycles at the homing speed.
  const double min_cycles = (kHome[1] - kStart[1]) / kHomingSpeed_rad_s / period_s;
  EXPECT_GE(static_cast<double>(moving_cycles), min_cycles);
  EXPECT_GT(static_cast<double>(compared), 0.9 * min_cycles)
      << "too few consecutive cycles observed";
  // Home held until the first command (with the configured gains), the ignored command never
  // applied; the first command after homing is tracked.
  EXPECT_TRUE(wait_until([&] { return sim_at(kHome, 0.03); }, 2.0));
  EXPECT_FALSE(sim_all_damped());
  EXPECT_EQ(chain_->set_targets(targets(kPose)), TargetResult::kAccepted);
  std::thread again([&] { stream(kPose, 3.0); });
  const bool reached = wait_until([&] { return sim_at(kPose, 0.03); }, 3.0);
  again.join();
  EXPECT_TRUE(reached);
  EXPECT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kActive);
}

TEST_F(ChainHomingOnSim, AJointOutsideItsLimitsIsNeverMovedAndHomingWaitsForAReset) {
  std::array<double, 6> start_q = kStart;
  start_q[1] = -0.05;  // neck_1's limits are [0, 3.665]; inside the limit check's 0.1 margin
  start(yam_motors_at(start_q), homing_chain(), true, recorder_.callback());
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kError, 5.0)) << chain_->snapshot().message;
  const std::string message = chain_->snapshot().message;
  EXPECT_NE(message.find("neck_1"), std::string::npos) << message;
  EXPECT_NE(message.find("-0.050 rad"), std::string::npos) << message;
  EXPECT_NE(message.find("[0.000, 3.665]"), std::string::npos) << message;
  EXPECT_EQ(count("homing_refused"), 1u);
  EXPECT_EQ(count("limit_exceeded"), 0u);
  EXPECT_FALSE(chain_->snapshot().homed);
  // A while later (counted in the chain's cycles): still ERROR, every MIT frame on the bus was
  // damping, nothing moved.
  const uint64_t refused_at = cycles();
  ASSERT_TRUE(wait_until([&] { return cycles() >= refused_at + 100; }, 10.0));
  EXPECT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kError);
  auto frames = seen();
  ASSERT_GT(frames.size(), 6u * 100u);
  for (const auto& f : frames) {
    ASSERT_EQ(f.kp_raw, 0u) << "a position-control frame to motor " << f.motor_id;
  }
  const auto st = sim_->status();
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(st[i].position_rad, start_q[i], 0.002) << i;
  for (const auto& s : recorder_.snapshots()) {
    ASSERT_TRUE(s.damping || s.lifecycle == ChainLifecycle::kConfigured);
  }
  // A reset with the joint still outside: refused again.
  chain_->request_reset();
  ASSERT_TRUE(wait_until([&] { return count("homing_refused") == 2; }, 10.0))
      << chain_->snapshot().message;
  EXPECT_EQ(chain_->snapshot().lifecycle, ChainLifecycle::kError);
  frames = seen();
  for (const auto& f : frames) {
    ASSERT_EQ(f.kp_raw, 0u) << "a position-control frame to motor " << f.motor_id;
  }
  // The operator puts the joint on its limit (set zero: exactly 0 rad), then resets: it homes.
  sim_->with_bank([](dm::MotorBank& bank, int64_t now_ns) {
    bank.motor(2)->handle(can::make_frame(2, dm::encode_special(dm::Special::kSetZero)), now_ns);
  });
  chain_->request_reset();
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 30.0)) << chain_->snapshot().message;
  EXPECT_TRUE(chain_->snapshot().homed);
  EXPECT_TRUE(wait_until([&] { return sim_at(kHome, 0.03); }, 2.0));
}

TEST_F(ChainHomingOnSim, AChainAlreadyAtHomeIsActiveAtOnce) {
  start(yam_motors_at(kHome), homing_chain(), true, recorder_.callback());
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 5.0)) << chain_->snapshot().message;
  const auto snaps = recorder_.snapshots();
  uint64_t active_cycle = 0;
  for (const auto& s : snaps) {
    if (s.lifecycle == ChainLifecycle::kActive) {
      active_cycle = s.cycle;
      break;
    }
    ASSERT_TRUE(s.damping) << "moved before ACTIVE at cycle " << s.cycle;
  }
  // The enable replies and the first cycle's are the two readings: ACTIVE in the first cycle
  // (a few more allowed for replies lost on a loaded machine).
  EXPECT_GE(active_cycle, 1u);
  EXPECT_LE(active_cycle, 5u);
  EXPECT_TRUE(chain_->snapshot().homed);
  EXPECT_EQ(count("command_while_homing"), 0u);
  // Holds home with the configured gains until the first command.
  EXPECT_TRUE(wait_until([&] { return !sim_all_damped(); }, 1.0));
  EXPECT_TRUE(sim_at(kHome, 0.01));
  EXPECT_EQ(chain_->set_targets(targets(kPose)), TargetResult::kAccepted);
}

TEST_F(ChainHomingOnSim, AnEStopDampsHomingWhichResumesFromWhereTheJointsAre) {
  start(yam_motors_at(kStart), homing_chain(), true, recorder_.callback());
  // Part of the way.
  ASSERT_TRUE(wait_until(
      [&] {
        const auto s = chain_->snapshot();
        return s.homing && !s.damping && s.home_remaining_rad < 1.2;
      },
      20.0))
      << chain_->snapshot().message;
  chain_->set_estop(true);
  ASSERT_TRUE(wait_until([&] { return sim_all_damped(); }, 1.0));
  const uint64_t engaged_at = cycles();
  ASSERT_TRUE(wait_until([&] { return cycles() >= engaged_at + 50; }, 10.0));
  auto s = chain_->snapshot();
  EXPECT_EQ(s.lifecycle, ChainLifecycle::kInactive);
  EXPECT_TRUE(s.estop);
  EXPECT_TRUE(s.homing);
  EXPECT_FALSE(s.homed);
  EXPECT_TRUE(sim_all_damped());
  const uint64_t released_at = cycles();
  chain_->set_estop(false);
  ASSERT_TRUE(lifecycle_is(ChainLifecycle::kActive, 30.0)) << chain_->snapshot().message;
  EXPECT_TRUE(chain_->snapshot().homed);
  EXPECT_TRUE(wait_until([&] { return sim_at(kHome, 0.03); }, 2.0));
  EXPECT_EQ(count("homing_refused"), 0u);
  // The first position-control cycle after the release starts at the measured joints: no jump.
  bool checked = false;
  for (const auto& r : recorder_.snapshots()) {
    if (r.cycle <= released_at || r.damping) continue;
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(r.setpoints[i].position_rad, r.motors[i].position_rad, 0.02) << "joint " << i;
    }
    checked = true;
    break;
  }
  EXPECT_TRUE(checked);
}

}  // namespace
}  // namespace egomi::motors::testing
