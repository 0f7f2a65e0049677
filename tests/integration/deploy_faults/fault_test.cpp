// End-to-end faults of the whole simulated robot (issue 10, docs/deploy.md "Faults"): the
// stack runs as real processes under egomi_launch --sim; the test watches the CAN buses the
// motor simulators serve and the DDS topics, and kills or injects:
//   - the gateway killed mid-episode: every driver damps within ik_svc's target timeout plus
//     the drivers' command timeout, and control comes back when the launcher restarts it;
//   - the replay server killed: the gateway holds (targets keep coming, constant), and once
//     the server is back only chunks of observations made after its return are executed;
//   - a driver killed (and not restarted for a while) shows LOST in `egomi_status` within
//     the health deadline, while every other service stays listed as it was;
//   - an e-stop on system/estop damps every motor of every chain in one control cycle (the
//     chain's first damping cycle, counted from the frames on its bus), for good;
//   - a simulated motor reporting overcurrent (its replies carry the fault from then on) fails its chain fast
//     while the other chains keep position control.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <mutex>

#include "egomi_msgs/EStop.h"
#include "egomi_msgs/EndEffector.h"
#include "services/config/config.hpp"
#include "services/core/clock.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "services/dm/dm_protocol.hpp"
#include "services/motors/chain_config.hpp"
#include "tests/integration/deploy_faults/bus_watch.hpp"
#include "tests/integration/deploy_faults/sim_stack.hpp"
#include "tests/support/dds_harness.hpp"

namespace egomi {
namespace {

using testing::BusWatch;
using testing::SimStack;
using testing::wait_until;

// The chains of the simulated robot as sim.yaml wires them (read as the drivers read them):
// bus URL, motor ids with their master (feedback) ids, command timeout.
struct Chain {
  std::string name;
  std::string bus;
  std::map<uint32_t, uint32_t> master_by_motor;
  double command_timeout_s = 0.0;
};

std::vector<Chain> chains_of_sim_config() {
  const auto file = config::ConfigFile::load(SimStack::sim_config());
  std::vector<Chain> out;
  for (const char* driver : {"arm_driver", "neck_driver"}) {
    const auto chains = file.section(driver).child("chains");
    for (const auto& name : chains.keys()) {
      const motors::ChainConfig c = motors::read_chain_config(chains.child(name), name);
      Chain chain{name, c.bus_url, {}, c.command_timeout_s};
      for (const auto& m : c.motors) chain.master_by_motor[m.id] = m.master_id;
      out.push_back(chain);
    }
  }
  return out;
}

double ik_target_timeout_s() {
  return config::ConfigFile::load(SimStack::sim_config()).section("ik_svc").get<double>("target_timeout_s", 0.15);
}

// The stack plus a watcher on every bus and a record of target/ee.
class FaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    chains_ = chains_of_sim_config();
    ASSERT_EQ(chains_.size(), 4U) << "torso, both arms and the neck";
    for (const auto& c : chains_) watches_.push_back(std::make_unique<BusWatch>(c.bus, c.master_by_motor));
    stack_ = std::make_unique<SimStack>(120.0, slow_restart_unit(), slow_restart_s());
    estop_ = std::make_unique<dds::Writer<msg::EStop>>(stack_->participant(), std::string(dds::topics::kEStop),
                                                      dds::QosProfile::kLatched);
    targets_ = std::make_unique<dds::Reader<msg::EeTarget>>(
        stack_->participant(), std::string(dds::topics::kTargetEe), dds::QosProfile::kCommand,
        [this](const msg::EeTarget& t, const dds::SampleMeta&) {
          const std::lock_guard lock(mutex_);
          received_.push_back({monotonic_ns(), t.stamp_ns(), t.observation_stamp_ns(), t.contributing_chunks(),
                               t.ee()[16], t.ee()[17], t.ee()[18]});
        });
  }

  void TearDown() override {
    targets_.reset();
    estop_.reset();
    if (stack_) {
      EXPECT_EQ(stack_->stop(), std::optional<int>(0)) << stack_->launcher_output();
    }
    stack_.reset();  // this test's own participant too
    // A clean stop leaves no shared memory behind; a process killed with SIGKILL cannot
    // remove its segments. Those are removed here, as `fastdds shm clean` and a reboot do on
    // the robot, and listed.
    const auto left = shm_.remove_added();
    if (killed_pid_ < 0) {
      EXPECT_EQ(left, std::vector<std::string>{}) << "left in /dev/shm by a clean run";
    }
    for (const auto& f : left) std::printf("removed /dev/shm/%s (left by the process killed with SIGKILL)\n", f.c_str());
  }

  virtual std::string slow_restart_unit() const { return ""; }
  virtual double slow_restart_s() const { return 30.0; }

  // The episode runs: targets arrive and every chain is under position control.
  void wait_for_episode() {
    const int64_t since = monotonic_ns();
    ASSERT_TRUE(wait_until([&] {
      std::size_t n = 0;
      {
        const std::lock_guard lock(mutex_);
        n = received_.size();
      }
      return n > 25 && std::all_of(watches_.begin(), watches_.end(),
                                   [&](const auto& w) { return w->controlled_after(since) > 50; });
    }, 90.0, 0.05)) << "the episode did not start\n" << stack_->launcher_output();
  }

  void kill_unit(const std::string& unit) {
    const pid_t pid = stack_->pid_of(unit);
    ASSERT_GT(pid, 0) << unit << " is not running";
    killed_pid_ = pid;
    kill_mono_ns_ = monotonic_ns();
    kill_rt_ns_ = realtime_ns();
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
  }

  struct Target {
    int64_t receive_mono_ns;
    int64_t stamp_ns;
    int64_t observation_stamp_ns;
    unsigned contributing;
    double x, y, z;  // right hand position
  };
  std::vector<Target> targets_copy() {
    const std::lock_guard lock(mutex_);
    return received_;
  }

  const testing::ShmSnapshot shm_;  // before anything of the stack exists
  std::vector<Chain> chains_;
  std::vector<std::unique_ptr<BusWatch>> watches_;
  std::unique_ptr<SimStack> stack_;
  std::unique_ptr<dds::Reader<msg::EeTarget>> targets_;
  // The operator's e-stop writer, there from the start as a real one would be (a writer made
  // just before the press may not be matched by the drivers yet).
  std::unique_ptr<dds::Writer<msg::EStop>> estop_;
  std::mutex mutex_;
  std::vector<Target> received_;
  pid_t killed_pid_ = -1;
  int64_t kill_mono_ns_ = 0;
  int64_t kill_rt_ns_ = 0;
};

TEST_F(FaultTest, KillingTheGatewayDampsEveryDriverWithinTheTimeouts) {
  ASSERT_NO_FATAL_FAILURE(wait_for_episode());
  kill_unit("egomi_policy_gateway.service");
  const double bound_s = ik_target_timeout_s() + chains_.front().command_timeout_s + 0.05;
  for (std::size_t i = 0; i < chains_.size(); ++i) {
    std::optional<int64_t> damped;
    ASSERT_TRUE(wait_until([&] { return (damped = watches_[i]->all_damped_after(kill_mono_ns_)).has_value(); }, 5.0, 0.01))
        << chains_[i].name << " was never damped after the gateway died";
    const double after_s = ns_to_s(*damped - kill_mono_ns_);
    EXPECT_LE(after_s, bound_s) << chains_[i].name;
    EXPECT_GT(after_s, 0.5 * ik_target_timeout_s()) << chains_[i].name << ": damped before the commands could stop";
    std::printf("%-10s damped %.0f ms after the gateway was killed (bound %.0f ms)\n", chains_[i].name.c_str(),
                after_s * 1e3, bound_s * 1e3);
  }
  // The launcher restarts the gateway (Restart=on-failure) and control comes back.
  const pid_t again = stack_->wait_for_new_pid("egomi_policy_gateway.service", killed_pid_, 15.0);
  ASSERT_GT(again, 0) << stack_->launcher_output();
  const int64_t restarted_ns = monotonic_ns();
  EXPECT_TRUE(wait_until([&] {
    return std::all_of(watches_.begin(), watches_.end(), [&](const auto& w) { return w->controlled_after(restarted_ns) > 50; });
  }, 60.0, 0.05)) << "position control did not come back after the gateway's restart";
}

// The replay server comes back after 4 s: longer than a chunk (1.6 s) plus hold_after_s (0.5 s).
class ServerLossTest : public FaultTest {
 protected:
  std::string slow_restart_unit() const override { return "egomi_replay_server.service"; }
  double slow_restart_s() const override { return 4.0; }
};

TEST_F(ServerLossTest, KillingTheReplayServerHoldsAndResumesWithFreshChunksOnly) {
  ASSERT_NO_FATAL_FAILURE(wait_for_episode());
  kill_unit("egomi_replay_server.service");
  const pid_t again = stack_->wait_for_new_pid("egomi_replay_server.service", killed_pid_, 15.0);
  ASSERT_GT(again, 0) << stack_->launcher_output();
  const int64_t back_rt_ns = realtime_ns();
  ASSERT_TRUE(wait_until([&] {
    const auto t = targets_copy();
    return !t.empty() && t.back().observation_stamp_ns > back_rt_ns &&
           std::count_if(t.begin(), t.end(), [&](const Target& x) { return x.observation_stamp_ns > back_rt_ns; }) > 50;
  }, 30.0, 0.05)) << "the gateway did not resume after the server came back\n" << stack_->unit_log("egomi_policy_gateway.service");
  const auto t = targets_copy();
  // Targets never stopped (the gateway holds rather than going silent, so nothing damps).
  double longest_gap_s = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i].receive_mono_ns < kill_mono_ns_) continue;
    longest_gap_s = std::max(longest_gap_s, ns_to_s(t[i].receive_mono_ns - t[i - 1].receive_mono_ns));
  }
  EXPECT_LE(longest_gap_s, 0.2) << "target/ee went silent while the server was down";
  // The last chunk from before the kill runs out (its 40 steps); after that nothing is
  // executed but holds: the last target while starved, then (after hold_after_s) the
  // measured pose of that moment. So past the chunk's end the old targets are piecewise
  // constant with at most one change, and no action beyond a chunk's horizon is ever used.
  int64_t last_obs_before_ns = 0;
  for (const auto& x : t) {
    if (x.observation_stamp_ns <= kill_rt_ns_) last_obs_before_ns = std::max(last_obs_before_ns, x.observation_stamp_ns);
  }
  const int64_t chunk_end_ns = last_obs_before_ns + s_to_ns(40 * 0.04 + 0.04);
  std::optional<Target> held;
  std::size_t holds = 0, changes = 0;
  bool resumed = false;
  for (const auto& x : t) {
    if (x.observation_stamp_ns > back_rt_ns) {
      if (!resumed) {
        EXPECT_EQ(x.contributing, 1U) << "the first target after the server's return mixes in an old chunk";
      }
      resumed = true;
      continue;
    }
    if (resumed) ADD_FAILURE() << "a chunk from before the server's return was executed after the resumption";
    if (x.stamp_ns <= chunk_end_ns || x.observation_stamp_ns > kill_rt_ns_) continue;
    ++holds;
    if (held && (std::abs(x.x - held->x) > 1e-9 || std::abs(x.y - held->y) > 1e-9 || std::abs(x.z - held->z) > 1e-9)) {
      ++changes;
    }
    held = x;
  }
  EXPECT_GT(holds, 25U) << "no held targets between the chunk's end and the server's return";
  EXPECT_LE(changes, 1U) << "targets moved while nothing but holds could be executed";
}

// The neck driver's unit restarts after 30 s here, so its loss stays visible.
class DriverLossTest : public FaultTest {
 protected:
  std::string slow_restart_unit() const override { return "egomi_neck_driver.service"; }
};

// The row of `service` in the newest table egomi_status printed, or "".
std::string newest_row(const std::string& output, const std::string& service) {
  const auto table = output.rfind("SERVICE ");
  if (table == std::string::npos) return "";
  std::istringstream lines(output.substr(table));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind(service + " ", 0) == 0) return line;
  }
  return "";
}

TEST_F(DriverLossTest, AKilledDriverShowsLostOnTheHealthTableWithinItsDeadline) {
  ASSERT_NO_FATAL_FAILURE(wait_for_episode());
  testing::Process status(testing::project_binary("egomi_status"), {"--domain", stack_->domain().str(), "--log-level", "warn"});
  ASSERT_TRUE(wait_until([&] { return newest_row(status.stdout_text(), "neck_driver").find(" ACTIVE ") != std::string::npos; },
                         15.0, 0.05)) << status.stdout_text();
  kill_unit("egomi_neck_driver.service");
  // Health every 1 s, LOST after --stale-s (3 s) without one, a table every second.
  const double deadline_s = 1.0 + 3.0 + 1.0 + 0.5;
  ASSERT_TRUE(wait_until([&] { return newest_row(status.stdout_text(), "neck_driver").find(" LOST ") != std::string::npos; },
                         deadline_s + 5.0, 0.02)) << status.stdout_text();
  const double after_s = ns_to_s(monotonic_ns() - kill_mono_ns_);
  std::printf("neck_driver LOST on the health table %.2f s after kill -9\n", after_s);
  EXPECT_LE(after_s, deadline_s);
  const std::string out = status.stdout_text();
  for (const char* other : {"arm_driver", "ik_svc", "policy_gateway", "gripper_left", "camera_svc"}) {
    EXPECT_EQ(newest_row(out, other).find(" LOST "), std::string::npos) << other << " shown lost too:\n" << out;
    EXPECT_NE(newest_row(out, other), "") << other << " missing from the table";
  }
  EXPECT_EQ(status.terminate(10.0), std::optional<int>(0));
}

TEST_F(FaultTest, AnEStopDampsEveryMotorOfEveryChainInOneCycleForGood) {
  ASSERT_NO_FATAL_FAILURE(wait_for_episode());
  // Both joint drivers and both gripper drivers match the e-stop writer.
  ASSERT_TRUE(estop_->wait_for_readers(4, 10.0)) << "the drivers did not match system/estop";
  const int64_t settle_ns = monotonic_ns();
  ASSERT_TRUE(wait_until([&] {
    return std::all_of(watches_.begin(), watches_.end(), [&](const auto& w) { return w->controlled_after(settle_ns) > 10; });
  }, 10.0, 0.01));
  msg::EStop e;
  e.engaged(true);
  e.source("fault_test");
  e.reason("end-to-end e-stop check");
  e.stamp_ns(realtime_ns());
  const int64_t sent_ns = monotonic_ns();  // before the write: every frame after it is counted
  ASSERT_TRUE(estop_->write(e));
  // How long the sample takes to reach a driver over DDS is the host's scheduling (measured
  // here under a load average of 8-12 on 2 cores: 2 to 8 control cycles, 15-44 ms), so it gets
  // only a loose bound, 1 s (250 cycles). What the chains do with it is judged on the bus,
  // in their own cycles: the first cycle that damps a motor damps every motor of the chain (no
  // position-control frame between a chain's first damping frame and the frame that completes
  // it), and no position control follows. That a chain damps in the cycle after set_estop() is
  // motor_chain_sim_test's EStopDampsFromTheNextCycle... (in-process, no DDS in between).
  std::vector<int64_t> damped_ns(chains_.size(), 0);
  for (std::size_t i = 0; i < chains_.size(); ++i) {
    std::optional<int64_t> damped;
    ASSERT_TRUE(wait_until([&] { return (damped = watches_[i]->all_damped_after(sent_ns)).has_value(); }, 1.0, 0.001))
        << chains_[i].name << " was not damped within 1 s of the e-stop";
    damped_ns[i] = *damped;
    const std::optional<int64_t> first = watches_[i]->first_damped_after(sent_ns);
    ASSERT_TRUE(first.has_value());
    const std::size_t in_between = watches_[i]->cycles_controlled_between(*first - 1, *damped);
    std::printf("%-10s every motor damped %.2f ms after the e-stop was published (%zu position-control cycles "
                "after it; %.2f ms from the chain's first damping frame to its last)\n",
                chains_[i].name.c_str(), ns_to_s(*damped - sent_ns) * 1e3,
                watches_[i]->cycles_controlled_between(sent_ns, *damped), ns_to_s(*damped - *first) * 1e3);
    EXPECT_EQ(in_between, 0U) << chains_[i].name << ": some motors were damped while others still got position control";
  }
  // Damped means damped: no position-control frame once every motor of a chain got its
  // damping frame.
  const auto later_ns = monotonic_ns() + s_to_ns(0.3);
  ASSERT_TRUE(wait_until([&] { return monotonic_ns() > later_ns; }, 1.0, 0.01));
  for (std::size_t i = 0; i < chains_.size(); ++i) {
    EXPECT_EQ(watches_[i]->controlled_after(damped_ns[i]), 0U) << chains_[i].name;
  }
}

TEST_F(FaultTest, AMotorErrorFailsItsChainFastWhileTheOthersHold) {
  ASSERT_NO_FATAL_FAILURE(wait_for_episode());
  std::size_t victim = 0;
  for (std::size_t i = 0; i < chains_.size(); ++i) victim = chains_[i].name == "arm_left" ? i : victim;
  const uint32_t motor = std::next(chains_[victim].master_by_motor.begin(), 2)->first;
  // The simulated motor reports overcurrent in every reply from now on, as a real one would.
  const int64_t injected_ns = monotonic_ns();
  ASSERT_TRUE(stack_->send_to_unit("motor_sim@arm_left", "fault " + std::to_string(motor) + " overcurrent"));
  std::optional<testing::FaultReply> fault;
  ASSERT_TRUE(wait_until([&] { return (fault = watches_[victim]->first_fault_reply_after(injected_ns)).has_value(); }, 2.0,
                         0.001)) << "motor " << motor << " never replied with the injected fault";
  EXPECT_EQ(fault->motor_id, motor);
  EXPECT_EQ(fault->state, static_cast<uint8_t>(can::dm::MotorState::kOverCurrent));
  std::optional<int64_t> damped;
  ASSERT_TRUE(wait_until([&] { return (damped = watches_[victim]->all_damped_after(fault->receive_mono_ns)).has_value(); },
                         2.0, 0.001)) << "arm_left was not damped after motor " << motor << " reported overcurrent";
  // Fail-fast is counted in the chain's own control cycles, which a loaded machine stretches
  // but does not add to. The chain confirms a fault in two consecutive replies (one corrupt
  // frame does not stop the robot) and damps in the cycle after: at most the cycle in flight
  // when the first fault reply arrived plus the confirming one run position control.
  const std::size_t cycles = watches_[victim]->cycles_controlled_between(fault->receive_mono_ns, *damped);
  const double after_ms = ns_to_s(*damped - fault->receive_mono_ns) * 1e3;
  std::printf("arm_left damped %.2f ms (%zu position-control cycles) after motor %u's first overcurrent reply, "
              "%.2f ms after the injection\n", after_ms, cycles, motor, ns_to_s(*damped - injected_ns) * 1e3);
  EXPECT_LE(cycles, 2U) << "fail-fast: every motor of the chain damped in the cycle after the confirming reply";
  EXPECT_LE(after_ms, 100.0) << "fail-fast: within 25 control periods even on a loaded machine";
  // Latched: still damped a while later; the other chains keep position control throughout.
  const int64_t check_ns = monotonic_ns();
  const int64_t until_ns = check_ns + s_to_ns(1.0);
  ASSERT_TRUE(wait_until([&] { return monotonic_ns() > until_ns; }, 2.0, 0.01));
  EXPECT_EQ(watches_[victim]->controlled_after(*damped), 0U) << "the failed chain went back to position control";
  for (std::size_t i = 0; i < chains_.size(); ++i) {
    if (i == victim) continue;
    EXPECT_GT(watches_[i]->controlled_after(check_ns), 100U) << chains_[i].name << " stopped holding";
    EXPECT_FALSE(watches_[i]->all_damped_after(injected_ns).has_value()) << chains_[i].name << " was damped too";
  }
}

}  // namespace
}  // namespace egomi
