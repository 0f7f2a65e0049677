// egomi_motor_sim as a process on a `udp:` bus of its own (group and port derived from a
// leased DDS domain id, so tests running at once never share a bus). The test is the
// driver: it sends frames from its own UdpBus and waits, always with a deadline, for the
// replies, matched by CAN id.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "services/can/bus_url.hpp"
#include "services/core/clock.hpp"
#include "services/dm/dm_protocol.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::can::dm {
namespace {

using egomi::testing::DomainLease;
using egomi::testing::Process;
using egomi::testing::project_binary;

const MotorLimits kDM4340 = model_limits(MotorModel::kDM4340);
const MotorLimits kDM4310 = model_limits(MotorModel::kDM4310);

const MotorLimits& yam_limits(uint32_t id) { return id <= 3 ? kDM4340 : kDM4310; }

std::span<const uint8_t, 8> eight(const CanFrame& f) { return std::span<const uint8_t, 8>(f.data.data(), 8); }

// The simulator with its stdin on a FIFO the test writes to (Process gives children
// /dev/null), started through sh so that the FIFO is opened by the child.
class SimProcess {
 public:
  explicit SimProcess(std::vector<std::string> extra_args) {
    url_ = "udp:239.74.164." + std::to_string(lease_.id() % 250 + 1) + ":" + std::to_string(45000 + lease_.id());
    fifo_ = (std::filesystem::temp_directory_path() / ("egomi-motor-sim-" + std::to_string(getpid()) + "-" +
                                                       std::to_string(lease_.id()) + ".fifo"))
                .string();
    ::unlink(fifo_.c_str());
    if (::mkfifo(fifo_.c_str(), 0600) != 0) throw std::runtime_error("mkfifo " + fifo_ + ": " + std::strerror(errno));
    // O_RDWR: opening does not wait for a reader, and the child's open for reading does not
    // wait for a writer.
    stdin_fd_ = ::open(fifo_.c_str(), O_RDWR | O_CLOEXEC);
    if (stdin_fd_ < 0) throw std::runtime_error("open " + fifo_ + ": " + std::strerror(errno));
    std::vector<std::string> args{"-c", "exec \"$0\" \"$@\" < " + fifo_, project_binary("egomi_motor_sim"),
                                  "--domain", lease_.str(), "--bus", url_};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    process_ = std::make_unique<Process>("/bin/sh", args);
    bus_ = open_bus(url_);
  }

  ~SimProcess() {
    if (process_->running()) process_->terminate(10.0);  // lets Fast DDS remove its /dev/shm files
    process_.reset();
    if (stdin_fd_ >= 0) ::close(stdin_fd_);
    ::unlink(fifo_.c_str());
  }

  bool wait_ready() {
    const bool ready = process_->wait_for_output("motor-sim: listening on " + url_, 20.0);
    if (!ready) ADD_FAILURE() << "no ready line\nstdout:\n" << process_->stdout_text() << "\nstderr:\n"
                              << process_->stderr_text();
    return ready;
  }

  void command(const std::string& line) {
    const std::string text = line + "\n";
    ASSERT_EQ(::write(stdin_fd_, text.data(), text.size()), static_cast<ssize_t>(text.size()));
    ASSERT_TRUE(process_->wait_for_output("motor-sim: ok " + line, 5.0)) << process_->stdout_text();
  }

  void send(uint32_t id, const Payload& p) {
    ASSERT_TRUE(bus_->send(make_frame(id, p))) << bus_->last_error();
  }

  // The first frame that `accept` takes before timeout_s; frames it rejects are skipped.
  std::optional<CanFrame> wait_frame(const std::function<bool(const CanFrame&)>& accept, double timeout_s) {
    const int64_t deadline = monotonic_ns() + s_to_ns(timeout_s);
    CanFrame f;
    while (monotonic_ns() < deadline) {
      if (bus_->receive(&f, deadline) == RecvStatus::kFrame && accept(f)) return f;
    }
    return std::nullopt;
  }

  std::optional<CanFrame> wait_reply(uint32_t master_id, double timeout_s = 2.0) {
    return wait_frame([master_id](const CanFrame& f) { return f.id == master_id && f.len == 8; }, timeout_s);
  }

  // One command, one reply: sends and waits for the motor's reply.
  std::optional<Feedback> exchange(uint32_t id, const Payload& p) {
    send(id, p);
    const auto reply = wait_reply(id + 0x10);
    if (!reply) return std::nullopt;
    return decode_feedback(eight(*reply), yam_limits(id));
  }

  Process& process() { return *process_; }
  CanBus& bus() { return *bus_; }

 private:
  DomainLease lease_;
  std::string url_;
  std::string fifo_;
  int stdin_fd_ = -1;
  std::unique_ptr<Process> process_;
  std::unique_ptr<CanBus> bus_;
};

TEST(DmMotorSimProcess, AnswersEachMotorOnItsMasterIdAndTracksCommands) {
  SimProcess sim({"--preset", "yam"});
  ASSERT_TRUE(sim.wait_ready());
  for (uint32_t id = 1; id <= 6; ++id) {
    const auto f = sim.exchange(id, encode_special(Special::kEnable));
    ASSERT_TRUE(f.has_value()) << "motor " << id;
    EXPECT_EQ(f->state, 0x1) << "motor " << id;
    EXPECT_EQ(f->id_nibble, id);
  }
  // 1.5 s of 0.5 rad targets at 200 Hz, each command answered by its own reply.
  std::vector<Feedback> last(7);
  for (int cycle = 0; cycle < 300; ++cycle) {
    for (uint32_t id = 1; id <= 6; ++id) {
      const auto f = sim.exchange(id, encode_mit({0.5, 0.0, 20.0, 1.0, 0.0}, yam_limits(id)));
      ASSERT_TRUE(f.has_value()) << "motor " << id << " cycle " << cycle;
      last[id] = *f;
    }
    const int64_t next = monotonic_ns() + 5'000'000;
    sim.wait_frame([](const CanFrame&) { return false; }, ns_to_s(next - monotonic_ns()));
  }
  for (uint32_t id = 1; id <= 6; ++id) {
    EXPECT_EQ(last[id].state, 0x1);
    EXPECT_NEAR(last[id].position_rad, 0.5, 0.02) << "motor " << id;
    EXPECT_NEAR(last[id].velocity_rad_s, 0.0, 0.1) << "motor " << id;
    EXPECT_GT(last[id].temp_rotor_C, 20.0);
  }
  EXPECT_EQ(sim.process().terminate(10.0), 0);
}

TEST(DmMotorSimProcess, RegistersOverTheBus) {
  SimProcess sim({"--motors", "2:DM4340,5:DM4310", "--timeout-register", "400"});
  ASSERT_TRUE(sim.wait_ready());
  const float expected[3] = {12.5f, 10.0f, 28.0f};
  for (uint8_t rid = 21; rid <= 23; ++rid) {
    const RegisterMessage request{2, RegisterOp::kRead, rid, 0};
    sim.send(kRegisterId, encode_register(request));
    const auto reply = sim.wait_frame([&](const CanFrame& f) { return f.id == 0x12 && is_register_reply(f.payload(), request); }, 2.0);
    ASSERT_TRUE(reply.has_value()) << register_name(rid);
    EXPECT_EQ(bits_float(decode_register(reply->payload())->raw), expected[rid - 21]) << register_name(rid);
  }
  const RegisterMessage read_timeout{5, RegisterOp::kRead, 9, 0};
  sim.send(kRegisterId, encode_register(read_timeout));
  auto reply = sim.wait_frame([&](const CanFrame& f) { return f.id == 0x15 && is_register_reply(f.payload(), read_timeout); }, 2.0);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(decode_register(reply->payload())->raw, 400u);
  const RegisterMessage write_mode{5, RegisterOp::kWrite, 10, 2};
  sim.send(kRegisterId, encode_register(write_mode));
  reply = sim.wait_frame([&](const CanFrame& f) { return f.id == 0x15 && is_register_reply(f.payload(), write_mode); }, 2.0);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(std::vector<uint8_t>(reply->payload().begin(), reply->payload().end()),
            (std::vector<uint8_t>{0x05, 0x00, 0x55, 0x0A, 0x02, 0x00, 0x00, 0x00}));
}

TEST(DmMotorSimProcess, StdinFaultsShowInFeedbackAndClear) {
  SimProcess sim({"--preset", "yam"});
  ASSERT_TRUE(sim.wait_ready());
  ASSERT_TRUE(sim.exchange(3, encode_special(Special::kEnable)).has_value());
  sim.command("fault 3 overcurrent");
  auto f = sim.exchange(3, encode_mit({0.0, 0.0, 10.0, 1.0, 0.0}, kDM4340));
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->state, 0xA);
  f = sim.exchange(2, encode_mit({0.0, 0.0, 10.0, 1.0, 0.0}, kDM4340));  // the others are fine
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->state, 0x0);
  sim.command("fault all lost_comm");
  f = sim.exchange(6, encode_mit({}, kDM4310));
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->state, 0xD);
  sim.command("clear");
  f = sim.exchange(3, encode_mit({}, kDM4340));
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->state, 0x0);
  // drop 2: two commands go unanswered, the third is answered.
  sim.command("drop 1 2");
  sim.send(1, encode_mit({}, kDM4340));
  sim.send(1, encode_mit({}, kDM4340));
  sim.send(1, encode_mit({}, kDM4340));
  EXPECT_TRUE(sim.wait_reply(0x11, 2.0).has_value());
  EXPECT_FALSE(sim.wait_reply(0x11, 0.3).has_value());
}

TEST(DmMotorSimProcess, StdinGarbageFramesAreVisibleOnTheBus) {
  SimProcess sim({"--preset", "yam"});
  ASSERT_TRUE(sim.wait_ready());
  sim.command("garbage 6");
  int on_master_ids = 0, wrong_length = 0, unknown_ids = 0;
  for (int i = 0; i < 6; ++i) {
    const auto f = sim.wait_frame([](const CanFrame&) { return true; }, 2.0);
    ASSERT_TRUE(f.has_value()) << "garbage frame " << i;
    const bool master = f->id >= 0x11 && f->id <= 0x16;
    if (master && f->len == 8) ++on_master_ids;
    if (master && f->len < 8) ++wrong_length;
    if (f->id >= 0x600 && f->id <= 0x6FF) ++unknown_ids;
  }
  EXPECT_EQ(on_master_ids, 2);
  EXPECT_EQ(wrong_length, 2);
  EXPECT_EQ(unknown_ids, 2);
}

TEST(DmMotorSimProcess, RoundTripIsNoShorterThanTwoFrameTimes) {
  SimProcess sim({"--motors", "1:DM4340", "--timing", "nominal"});
  ASSERT_TRUE(sim.wait_ready());
  int64_t min_rtt_ns = INT64_MAX;
  for (int i = 0; i < 50; ++i) {
    const int64_t t0 = monotonic_ns();
    ASSERT_TRUE(sim.exchange(1, encode_mit({}, kDM4340)).has_value());
    min_rtt_ns = std::min(min_rtt_ns, monotonic_ns() - t0);
  }
  EXPECT_GE(min_rtt_ns, 222'000);  // 111 µs command + 111 µs reply at 1 Mbit/s
  RecordProperty("min_rtt_us", std::to_string(min_rtt_ns / 1000));
  EXPECT_EQ(sim.process().terminate(10.0), 0);
}

TEST(DmMotorSimProcess, ACycleOfSixMotorsTakesTwelveFrameTimes) {
  SimProcess sim({"--preset", "yam", "--timing", "nominal"});
  ASSERT_TRUE(sim.wait_ready());
  int64_t min_cycle_ns = INT64_MAX;
  for (int cycle = 0; cycle < 20; ++cycle) {
    const int64_t t0 = monotonic_ns();
    for (uint32_t id = 1; id <= 6; ++id) sim.send(id, encode_mit({}, yam_limits(id)));
    std::vector<bool> seen(7, false);
    for (int n = 0; n < 6; ++n) {
      const auto f = sim.wait_frame([](const CanFrame& fr) { return fr.id >= 0x11 && fr.id <= 0x16; }, 2.0);
      ASSERT_TRUE(f.has_value()) << "cycle " << cycle << " reply " << n;
      seen[f->id - 0x10] = true;
    }
    for (uint32_t id = 1; id <= 6; ++id) EXPECT_TRUE(seen[id]) << "motor " << id;
    min_cycle_ns = std::min(min_cycle_ns, monotonic_ns() - t0);
  }
  // 6 commands + 6 replies of 111 µs: the chain cannot cycle faster than ~750 Hz.
  EXPECT_GE(min_cycle_ns, 12 * 111'000);
  RecordProperty("min_cycle_us", std::to_string(min_cycle_ns / 1000));
}

TEST(DmMotorSimProcess, MotorsStartAtTheInitialPositionsOfTheCommandLine) {
  const double q[] = {0.0, 2.2, 0.9, -0.271, 0.0, 0.0};
  SimProcess sim({"--preset", "yam", "--initial-position-rad", "0,2.2,0.9,-0.271,0,0"});
  ASSERT_TRUE(sim.wait_ready());
  for (uint32_t id = 1; id <= 6; ++id) {
    const auto f = sim.exchange(id, encode_special(Special::kEnable));
    ASSERT_TRUE(f.has_value()) << "motor " << id;
    EXPECT_NEAR(f->position_rad, q[id - 1], 0.001) << "motor " << id;
  }
  EXPECT_EQ(sim.process().terminate(10.0), 0);
}

TEST(DmMotorSimProcess, AWrongCountOfInitialPositionsFailsAtStartUpNamingTheKey) {
  Process flag(project_binary("egomi_motor_sim"),
               {"--preset", "yam", "--initial-position-rad", "0,2.2,0.9"});
  EXPECT_EQ(flag.wait_exit(20.0), 2);
  EXPECT_NE(flag.stderr_text().find("initial_position_rad"), std::string::npos) << flag.stderr_text();
  const std::string config = (std::filesystem::temp_directory_path() /
                              ("egomi-motor-sim-initial-" + std::to_string(getpid()) + ".yaml"))
                                 .string();
  {
    std::FILE* f = std::fopen(config.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("motor_sim_neck:\n  preset: yam\n"
               "  initial_position_rad: [0, 2.2, 0.9, -0.271, 0, 0, 0]\n",
               f);
    std::fclose(f);
  }
  Process file(project_binary("egomi_motor_sim"), {"--config", config, "--section", "motor_sim_neck"});
  EXPECT_EQ(file.wait_exit(20.0), 2);
  ::unlink(config.c_str());
  EXPECT_NE(file.stderr_text().find("motor_sim_neck.initial_position_rad"), std::string::npos)
      << file.stderr_text();
  EXPECT_NE(file.stderr_text().find("found 7"), std::string::npos) << file.stderr_text();
}

TEST(DmMotorSimProcess, BadMotorListFailsAtStartUp) {
  Process sim(project_binary("egomi_motor_sim"), {"--motors", "1:DM9999"});
  EXPECT_EQ(sim.wait_exit(20.0), 2);
}

}  // namespace
}  // namespace egomi::can::dm
