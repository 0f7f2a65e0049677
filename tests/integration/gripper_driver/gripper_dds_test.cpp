// The gripper_driver service as a real process over real DDS, on the simulated 2F-85 that
// this test hosts on a pty: a command on gripper/left/command moves the simulated fingers
// and comes back on gripper/left/state; a NaN closure is rejected and counted on health; a
// major fault holds ERROR until `egomi_gripper_reset`; an e-stop stops the fingers with the
// next bus request and drops commands until its release; drive-by-wire commands from the
// trigger tool at 60 Hz reach the gripper within a bus cycle or two. Promptness is counted in
// the Modbus requests the simulator receives, never in milliseconds of this host's time; only
// loose sanity bounds (a second) are wall-clock.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <limits>
#include <mutex>
#include <vector>

#include "egomi_msgs/EStop.h"
#include "egomi_msgs/Gripper.h"
#include "egomi_msgs/Health.h"
#include "gripper_driver/calibration.hpp"
#include "gripper_driver/gripper_simulator.hpp"
#include "gripper_driver/modbus_rtu.hpp"
#include "services/core/clock.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::testing {
namespace {

using gripper::GripperSimulator;
using gripper::SimulatorOptions;

class GripperDds : public ::testing::Test {
 protected:
  void SetUp() override {
    SimulatorOptions o;
    o.link_path = "/tmp/egomi-gripper-dds-" + std::to_string(getpid());
    o.model.activation_s = 0.2;
    o.model.object_raw = 120;
    sim_ = std::make_unique<GripperSimulator>(o);
    config_ = "/tmp/egomi-gripper-dds-" + std::to_string(getpid()) + ".yaml";
    std::ofstream(config_) << "gripper_driver:\n  side: left\n  device: " << sim_->device_path()
                           << "\ngripper_trigger:\n  rate_hz: 60\n  period_s: 1.0\n";
    participant_ = dds::Participant::create(localhost_options(domain_.id(), "gripper_test"));
    state_reader_ = std::make_unique<dds::Reader<msg::GripperState>>(
        participant_, dds::topics::gripper_state("left"), dds::QosProfile::kSensor,
        [this](const msg::GripperState& s, const dds::SampleMeta&) {
          const std::lock_guard lock(mutex_);
          last_ = s;
          ++states_;
        });
    health_reader_ = std::make_unique<dds::Reader<msg::Health>>(
        participant_, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
        [this](const msg::Health& h, const dds::SampleMeta&) {
          if (h.service() != "gripper_driver") return;
          const std::lock_guard lock(mutex_);
          health_ = h;
        });
    command_writer_ = std::make_unique<dds::Writer<msg::GripperCommand>>(
        participant_, dds::topics::gripper_command("left"), dds::QosProfile::kCommand);
    driver_ = std::make_unique<Process>(project_binary("egomi_gripper_driver"),
                                        std::vector<std::string>{"--domain", domain_.str(), "--config", config_});
  }

  void TearDown() override {
    if (driver_) {
      EXPECT_EQ(driver_->terminate(10.0), std::optional<int>(0)) << driver_->stderr_text();
    }
    driver_.reset();
    command_writer_.reset();
    state_reader_.reset();
    health_reader_.reset();
    participant_.reset();
    std::remove(config_.c_str());
    EXPECT_EQ(shm_.added(), std::vector<std::string>{});
  }

  msg::GripperState last() {
    const std::lock_guard lock(mutex_);
    return last_;
  }
  bool state_is(const std::function<bool(const msg::GripperState&)>& p, double timeout_s) {
    return wait_until([&] {
      const std::lock_guard lock(mutex_);
      return states_ > 0 && p(last_);
    }, timeout_s);
  }
  uint64_t health_count(const std::string& reason) {
    const std::lock_guard lock(mutex_);
    for (const auto& e : health_.errors()) {
      if (e.reason() == reason) return e.count();
    }
    return 0;
  }
  void send(float closure) {
    msg::GripperCommand c;
    c.stamp_ns(realtime_ns());
    c.seq(seq_++);
    c.closure(closure);
    c.speed(1.0F);
    c.force(0.5F);
    command_writer_->write(c);
  }
  bool active() {
    return state_is([](const msg::GripperState& s) {
      return s.driver_state() == msg::LIFECYCLE_ACTIVE && s.activated();
    }, 10.0);
  }

  const ShmSnapshot shm_;
  const DomainLease domain_;
  std::unique_ptr<GripperSimulator> sim_;
  std::string config_;
  std::shared_ptr<dds::Participant> participant_;
  std::mutex mutex_;
  msg::GripperState last_;
  msg::Health health_;
  uint64_t states_ = 0;
  uint32_t seq_ = 0;
  std::unique_ptr<dds::Reader<msg::GripperState>> state_reader_;
  std::unique_ptr<dds::Reader<msg::Health>> health_reader_;
  std::unique_ptr<dds::Writer<msg::GripperCommand>> command_writer_;
  std::unique_ptr<Process> driver_;
};

TEST_F(GripperDds, CommandTopicMovesTheSimulatedFingersAndStateComesBack) {
  ASSERT_TRUE(active()) << driver_->stderr_text();
  ASSERT_TRUE(command_writer_->wait_for_readers(1, 10.0));
  send(1.0F);
  ASSERT_TRUE(state_is([](const msg::GripperState& s) { return s.object() == msg::GRIPPER_CONTACT_CLOSING; }, 5.0));
  const msg::GripperState s = last();
  EXPECT_EQ(s.position_raw(), 120);
  EXPECT_EQ(s.requested_raw(), 228);
  EXPECT_NEAR(s.closure(), (120.0 - 3.0) / 225.0, 1e-6);
  EXPECT_EQ(sim_->status().gPO, 120);
  EXPECT_EQ(s.fault_name(), "");
  // A NaN closure moves nothing and is counted on health.
  send(std::numeric_limits<float>::quiet_NaN());
  ASSERT_TRUE(wait_until([&] { return health_count("nan_closure") == 1; }, 5.0));
  EXPECT_EQ(sim_->command().rPR, 228);
  send(0.0F);
  ASSERT_TRUE(state_is([](const msg::GripperState& s2) {
    return s2.object() == msg::GRIPPER_AT_POSITION && s2.position_raw() == 3;
  }, 5.0));
}

TEST_F(GripperDds, MajorFaultHoldsErrorUntilGripperReset) {
  ASSERT_TRUE(active()) << driver_->stderr_text();
  sim_->inject_fault(gripper::kFaultOvercurrent);
  ASSERT_TRUE(state_is([](const msg::GripperState& s) {
    return s.driver_state() == msg::LIFECYCLE_ERROR && s.fault_name() == "overcurrent" && s.fault_code() == 0x0E;
  }, 5.0));
  Process reset(project_binary("egomi_gripper_reset"),
                {"--domain", domain_.str(), "--side", "left", "--timeout-s", "10"});
  EXPECT_EQ(reset.wait_exit(20.0), std::optional<int>(0)) << reset.stderr_text();
  ASSERT_TRUE(active());
  EXPECT_EQ(last().fault_name(), "");
  EXPECT_EQ(sim_->status().gFLT, 0);
}

// Requests the simulator received from `from_real_ns` on, up to and including the first one
// `is_target` accepts; nullopt if none did.
std::optional<std::size_t> requests_until(const std::vector<gripper::ReceivedFrame>& frames, int64_t from_real_ns,
                                          const std::function<bool(const gripper::ReceivedFrame&)>& is_target) {
  std::size_t n = 0;
  for (const auto& f : frames) {
    if (f.real_ns < from_real_ns) continue;
    ++n;
    if (is_target(f)) return n;
  }
  return std::nullopt;
}

TEST_F(GripperDds, AnEStopStopsTheFingersAtTheNextRequestAndDropsCommandsUntilReleased) {
  ASSERT_TRUE(active()) << driver_->stderr_text();
  dds::Writer<msg::EStop> estop(participant_, std::string(dds::topics::kEStop), dds::QosProfile::kLatched);
  ASSERT_TRUE(estop.wait_for_readers(1, 10.0));
  ASSERT_TRUE(command_writer_->wait_for_readers(1, 10.0));
  send(1.0F);
  ASSERT_TRUE(wait_until([&] { return sim_->command().rGTO && sim_->command().rPR == 228; }, 5.0));
  const auto engage = [&](bool engaged, int64_t stamp_ns) {
    msg::EStop e;
    e.stamp_ns(stamp_ns);
    e.engaged(engaged);
    e.source("gripper_test");
    e.reason("test");
    return estop.write(e);
  };
  const int64_t engaged_real_ns = realtime_ns();
  ASSERT_TRUE(engage(true, engaged_real_ns));
  // Loose sanity bound only: the check is the count of requests below.
  const auto is_stop = [](const gripper::ReceivedFrame& f) { return f.command && !f.command->rGTO; };
  std::optional<std::size_t> stop_request;
  ASSERT_TRUE(wait_until([&] {
    stop_request = requests_until(sim_->frames(), engaged_real_ns, is_stop);
    return stop_request.has_value();
  }, 1.0, 0.0002)) << "the fingers were never stopped";
  EXPECT_FALSE(sim_->command().rGTO);
  std::printf("stop (rGTO = 0) was request %zu at the gripper after the e-stop\n", *stop_request);
  // The stop does not wait for a poll: it is the driver's next request once it holds the
  // e-stop (min_request_interval_s after the previous exchange), so at most the one request
  // already under way when the e-stop was published comes before it; one more is allowed for
  // the e-stop's delivery over DDS.
  EXPECT_LE(*stop_request, 3U);
  EXPECT_EQ(sim_->command().rPR, 228) << "stopped where it was, not re-targeted";
  // Commands while engaged are dropped and counted; nothing moves after the release either.
  send(0.0F);
  ASSERT_TRUE(wait_until([&] { return health_count("command_during_estop") >= 1; }, 5.0));
  const int64_t released_real_ns = realtime_ns();
  ASSERT_TRUE(engage(false, released_real_ns));
  // Thirty bus cycles after the release (0.24 s at 125 Hz), none of them a command.
  const auto requests_since_release = [&] {
    const auto frames = sim_->frames();
    return std::count_if(frames.begin(), frames.end(),
                         [&](const gripper::ReceivedFrame& f) { return f.real_ns >= released_real_ns; });
  };
  ASSERT_TRUE(wait_until([&] { return requests_since_release() >= 30; }, 5.0));
  const auto written_after_release =
      requests_until(sim_->frames(), released_real_ns, [](const gripper::ReceivedFrame& f) { return f.command.has_value(); });
  EXPECT_FALSE(written_after_release.has_value()) << "a command from before the release was replayed";
  EXPECT_FALSE(sim_->command().rGTO);
  send(0.0F);
  ASSERT_TRUE(wait_until([&] { return sim_->command().rGTO && sim_->command().rPR == 3; }, 5.0))
      << "a new command after the release was not applied";
}

TEST_F(GripperDds, DriveByWireCommandsAtSixtyHertzReachTheGripperWithinABusCycleOrTwo) {
  ASSERT_TRUE(active()) << driver_->stderr_text();
  sim_->set_object_raw(std::nullopt);
  std::mutex m;
  std::vector<std::pair<int64_t, float>> commands;  // stamp_ns, closure
  dds::Reader<msg::GripperCommand> tap(participant_, dds::topics::gripper_command("left"),
                                       dds::QosProfile::kCommand,
                                       [&](const msg::GripperCommand& c, const dds::SampleMeta&) {
                                         const std::lock_guard lock(m);
                                         commands.emplace_back(c.stamp_ns(), c.closure());
                                       });
  sim_->clear_frames();
  Process trigger(project_binary("egomi_gripper_trigger"),
                  {"--domain", domain_.str(), "--config", config_, "--side", "left", "--duration-s", "3",
                   "--wait-readers", "2"});
  ASSERT_EQ(trigger.wait_exit(20.0), std::optional<int>(0)) << trigger.stderr_text();
  ASSERT_TRUE(wait_until([&] { return sim_->frames().size() > 0; }, 1.0));
  const auto frames = sim_->frames();
  const std::lock_guard lock(m);
  ASSERT_GE(commands.size(), 150U) << "fewer than 50 Hz of commands over 3 s";
  const gripper::Calibration cal;
  // For each new target: the requests the gripper received from the command's stamp up to
  // and including the FC23 that carries it (1: the very next request).
  std::vector<std::size_t> requests;
  std::vector<double> lags_ms;  // printed, not asserted: this host's speed
  int superseded = 0;
  uint8_t previous = 255;
  // The first commands may race the driver's discovery of the trigger's writer.
  for (std::size_t i = 10; i + 1 < commands.size(); ++i) {
    const uint8_t raw = cal.position_raw(commands[i].second);
    if (raw == previous) continue;
    previous = raw;
    const auto carries = [&](const gripper::ReceivedFrame& f) { return f.command && f.command->rPR == raw; };
    const auto n = requests_until(frames, commands[i].first, carries);
    // Superseded: the next command's target reached the gripper first (or this one never did).
    const uint8_t next_raw = cal.position_raw(commands[i + 1].second);
    const auto next = next_raw == raw ? std::nullopt
                                      : requests_until(frames, commands[i].first, [&](const gripper::ReceivedFrame& f) {
                                          return f.command && f.command->rPR == next_raw;
                                        });
    if (!n || (next && *next < *n)) {
      ++superseded;
      continue;
    }
    requests.push_back(*n);
    const auto hit = std::find_if(frames.begin(), frames.end(), [&](const gripper::ReceivedFrame& f) {
      return f.real_ns >= commands[i].first && carries(f);
    });
    lags_ms.push_back(1e-6 * static_cast<double>(hit->real_ns - commands[i].first));
  }
  ASSERT_GT(requests.size(), 100U);
  std::sort(requests.begin(), requests.end());
  std::sort(lags_ms.begin(), lags_ms.end());
  const std::size_t median = requests[requests.size() / 2];
  const std::size_t p95 = requests[requests.size() * 95 / 100];
  // A command is written by the next bus cycle after the driver receives it: the request
  // under way when it arrives, then its own FC23. The p95 allows one cycle more for DDS.
  EXPECT_LE(median, 2U) << "median: the command went out with request " << median;
  EXPECT_LE(p95, 3U) << "p95: the command went out with request " << p95;
  // Superseded is right when two commands reach the driver within one cycle (it writes the
  // newest), which a loaded host's DDS delivery makes happen now and then; a driver that loses
  // commands supersedes far more (writing every third cycle only: about 30 %; seen under two
  // busy loops: up to 9 %).
  EXPECT_LE(superseded, static_cast<int>(requests.size() / 5)) << superseded << " commands never reached the gripper";
  EXPECT_LT(lags_ms.back(), 1000.0) << "sanity bound: a command took a second to reach the gripper";
  std::printf("drive-by-wire: %zu commands, at the gripper with request median %zu p95 %zu max %zu; "
              "lag median %.2f ms p95 %.2f ms max %.2f ms; %d superseded\n",
              commands.size(), median, p95, requests.back(), lags_ms[lags_ms.size() / 2],
              lags_ms[lags_ms.size() * 95 / 100], lags_ms.back(), superseded);
}

// `./egomi gripper-sim` as a process: it announces its device, which answers the manual's
// activation frame with the manual's reply, and stops cleanly on SIGTERM.
TEST(GripperSimProcess, AnnouncesItsDeviceAndAnswersTheManualsFrames) {
  const ShmSnapshot shm;
  const DomainLease domain;
  const std::string link = "/tmp/egomi-gripper-simproc-" + std::to_string(getpid());
  {
    Process sim(project_binary("egomi_gripper_sim"), {"--domain", domain.str(), "--link", link});
    ASSERT_TRUE(sim.wait_for_output("gripper-sim: device " + link, 10.0)) << sim.stderr_text();
    const int fd = ::open(link.c_str(), O_RDWR | O_NOCTTY);
    ASSERT_GE(fd, 0);
    termios tio{};
    tcgetattr(fd, &tio);
    cfmakeraw(&tio);
    tcsetattr(fd, TCSANOW, &tio);
    const gripper::Bytes activate = gripper::write_registers_request(
        9, gripper::kCommandAddress, gripper::CommandRegisters::activate().to_registers());
    ASSERT_EQ(::write(fd, activate.data(), activate.size()), static_cast<ssize_t>(activate.size()));
    gripper::Bytes reply;
    ASSERT_TRUE(wait_until([&] {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 10) > 0) {
        uint8_t buf[32];
        const ssize_t n = ::read(fd, buf, sizeof(buf));
        if (n > 0) reply.insert(reply.end(), buf, buf + n);
      }
      return reply.size() >= 8;
    }, 2.0));
    EXPECT_EQ(gripper::to_hex(reply), "09 10 03 E8 00 03 01 30");
    ::close(fd);
    EXPECT_EQ(sim.terminate(10.0), std::optional<int>(0));
  }
  EXPECT_FALSE(std::filesystem::exists(link));
  EXPECT_EQ(shm.added(), std::vector<std::string>{});
}

}  // namespace
}  // namespace egomi::testing
