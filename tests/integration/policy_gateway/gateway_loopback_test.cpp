// The gateway service end to end, as real processes over loopback DDS and websocket: the
// test publishes state/ee and camera/head from the synthetic demonstration on the 25 Hz
// grid, the replay server (nearest mode, 40 +- 20 ms) answers, and target/ee must follow
// the demonstration in absolute time. Malformed chunks publish nothing and are counted by
// reason on health; a killed and restarted server starves the gateway, then it reconnects.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "egomi_msgs/EndEffector.h"
#include "egomi_msgs/Health.h"
#include "egomi_msgs/Image.h"
#include "policy_gateway/episode.hpp"
#include "services/core/clock.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::gateway {
namespace {

using testing::DomainLease;
using testing::Process;
using testing::project_binary;
using testing::ShmSnapshot;
using testing::wait_until;
constexpr int64_t kDtNs = 40'000'000;

std::unique_ptr<Process> start_server(std::vector<std::string> extra, const std::string& port, std::string& bound) {
  std::vector<std::string> args = {"--port", port, "--mode", "nearest", "--log-level", "warn"};
  args.insert(args.end(), extra.begin(), extra.end());
  auto p = std::make_unique<Process>(project_binary("egomi_replay_server"), args);
  EXPECT_TRUE(p->wait_for_output("listening on ws://127.0.0.1:", 10.0)) << p->stderr_text();
  const std::string out = p->stdout_text();
  const std::size_t colon = out.rfind(':');
  bound = out.substr(colon + 1, out.find('\n', colon) - colon - 1);
  return p;
}

// Test side: publishes the demo on the grid, records target/ee and the gateway's health.
class Rig {
 public:
  explicit Rig(uint32_t domain)
      : participant_(dds::Participant::create(testing::localhost_options(domain, "rig"))),
        state_writer_(participant_, std::string(dds::topics::kStateEe), dds::QosProfile::kSensor),
        head_writer_(participant_, std::string(dds::topics::kCameraHead), dds::QosProfile::kImage),
        target_reader_(participant_, std::string(dds::topics::kTargetEe), dds::QosProfile::kCommand,
                       [this](const msg::EeTarget& t, const dds::SampleMeta&) {
                         const std::lock_guard lock(mutex_);
                         targets_.push_back(t);
                       }),
        health_reader_(participant_, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
                       [this](const msg::Health& h, const dds::SampleMeta&) {
                         if (h.service() != "policy_gateway") return;
                         const std::lock_guard lock(mutex_);
                         health_ = h;
                       }) {
    base_ns_ = (realtime_ns() / kDtNs + 1) * kDtNs;
    publisher_ = std::thread([this] { publish(); });
  }
  ~Rig() {
    stop_ = true;
    publisher_.join();
  }
  std::vector<msg::EeTarget> targets() {
    const std::lock_guard lock(mutex_);
    return targets_;
  }
  void clear_targets() {
    const std::lock_guard lock(mutex_);
    targets_.clear();
  }
  uint64_t counter(const std::string& reason) {
    const std::lock_guard lock(mutex_);
    for (const auto& e : health_.errors()) {
      if (e.reason() == reason) return e.count();
    }
    return 0;
  }
  std::optional<msg::LoopStats> loop(const std::string& name) {
    const std::lock_guard lock(mutex_);
    for (const auto& l : health_.loops()) {
      if (l.name() == name) return l;
    }
    return std::nullopt;
  }
  int64_t base_ns() const { return base_ns_; }
  const Episode& episode() const { return episode_; }

 private:
  // Frame n at stamp base + n * dt, for at most 40 s (bounded).
  void publish() {
    auto image = std::make_unique<msg::ImageHd>();
    image->width_px(64);
    image->height_px(48);
    image->step_bytes(64 * 3);
    image->encoding(msg::kPixelRgb8);
    for (std::size_t n = 0; n < 1000 && !stop_; ++n) {
      const int64_t stamp = base_ns_ + static_cast<int64_t>(n) * kDtNs;
      while (!stop_ && realtime_ns() < stamp) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      msg::EeState s;
      s.stamp_ns(stamp);
      s.seq(static_cast<uint32_t>(n));
      s.layout(msg::ROT6D_COLUMNS);
      const math::EeVector& v = episode_.frame(n % episode_.size());
      for (int k = 0; k < math::kEeDim; ++k) s.ee()[static_cast<std::size_t>(k)] = v[k];
      state_writer_.write(s);
      image->stamp_ns(stamp);
      image->seq(static_cast<uint32_t>(n));
      image->data()[0] = static_cast<uint8_t>(n);
      head_writer_.write(*image);
    }
  }

  Episode episode_ = Episode::synthetic();
  std::shared_ptr<dds::Participant> participant_;
  dds::Writer<msg::EeState> state_writer_;
  dds::Writer<msg::ImageHd> head_writer_;
  dds::Reader<msg::EeTarget> target_reader_;
  dds::Reader<msg::Health> health_reader_;
  std::mutex mutex_;
  std::vector<msg::EeTarget> targets_;
  msg::Health health_;
  int64_t base_ns_ = 0;
  std::atomic<bool> stop_{false};
  std::thread publisher_;
};

std::string write_config(const std::string& port, const std::string& extra = "") {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("egomi-gateway-test-" + std::to_string(getpid()) + ".yaml")).string();
  std::ofstream(path) << "policy_gateway:\n"
                         "  server:\n    url: ws://127.0.0.1:" << port << "\n"
                         "    receive_timeout_s: 0.5\n    connect_timeout_s: 0.5\n"
                         "    backoff_initial_s: 0.05\n    backoff_max_s: 0.2\n"
                         "  observation:\n    camera_keys: {head: cam_high, wrist_left: '', wrist_right: ''}\n"
                         "    max_skew_s: 0.05\n"
                      << extra;
  return path;
}

std::unique_ptr<Process> start_gateway(const DomainLease& domain, const std::string& config) {
  return std::make_unique<Process>(project_binary("egomi_policy_gateway"),
                                   std::vector<std::string>{"--config", config, "--domain", domain.str(), "--log-level", "warn"});
}

TEST(GatewayLoopbackTest, TargetsFollowTheDemonstrationInAbsoluteTimeUnderJitteredLatency) {
  const ShmSnapshot shm;
  const DomainLease domain;
  std::string port;
  auto server = start_server({"--latency-ms", "40", "--jitter-ms", "20", "--seed", "7"}, "0", port);
  const std::string config = write_config(port);
  {
    auto gateway = start_gateway(domain, config);
    Rig rig(domain.id());
    ASSERT_TRUE(wait_until([&] { return rig.targets().size() >= 75; }, 30.0)) << gateway->stderr_text();
    ASSERT_TRUE(wait_until([&] { return rig.counter("chunks_received") >= 20; }, 5.0));
    const auto targets = rig.targets();
    int ensembled = 0;
    for (const msg::EeTarget& t : targets) {
      EXPECT_EQ(t.stamp_ns() % kDtNs, 0) << "tick not on the 25 Hz grid";
      EXPECT_LE(t.observation_stamp_ns(), t.stamp_ns());
      if (t.contributing_chunks() == 0) continue;
      ensembled += t.contributing_chunks() > 1;
      const auto n = static_cast<std::size_t>((t.stamp_ns() - rig.base_ns()) / kDtNs);
      const math::EeVector& expected = rig.episode().frame(n % rig.episode().size());
      double err = 0.0;
      for (int k = 0; k < math::kEeDim; ++k) err = std::max(err, std::abs(t.ee()[static_cast<std::size_t>(k)] - expected[k]));
      EXPECT_LT(err, 1e-4) << "target for frame " << n << " is off by " << err;
    }
    EXPECT_GT(ensembled, 20) << "chunks should overlap";
    const auto inference = rig.loop("inference");
    ASSERT_TRUE(inference.has_value());
    EXPECT_GT(inference->latency_p50_ms(), 15.0);
    EXPECT_LT(inference->latency_p50_ms(), 120.0);
    EXPECT_EQ(gateway->terminate(10.0), 0) << gateway->stderr_text();
  }
  server->terminate(5.0);
  std::filesystem::remove(config);
  EXPECT_TRUE(shm.added().empty());
}

TEST(GatewayLoopbackTest, MalformedChunksPublishNothingAndAreCountedByReason) {
  const ShmSnapshot shm;
  const DomainLease domain;
  const std::pair<const char*, const char*> cases[] = {
      {"nan", "rejected_non_finite"},       {"wrong_shape", "rejected_wrong_shape"},
      {"wrong_dtype", "rejected_wrong_dtype"}, {"truncated", "rejected_truncated_msgpack"},
      {"string_keys", "rejected_string_keys"}, {"error_1011", "server_error"}};
  {
    Rig rig(domain.id());
    for (const auto& [fault, reason] : cases) {
      SCOPED_TRACE(fault);
      std::string port;
      auto server = start_server({"--latency-ms", "5", "--fault", fault}, "0", port);
      const std::string config = write_config(port);
      auto gateway = start_gateway(domain, config);
      EXPECT_TRUE(wait_until([&] { return rig.counter(reason) >= 2; }, 15.0)) << gateway->stderr_text();
      EXPECT_EQ(rig.counter("chunks_received"), 0U);
      EXPECT_TRUE(rig.targets().empty()) << "a target was published from a malformed chunk";
      EXPECT_EQ(gateway->terminate(10.0), 0);
      server->terminate(5.0);
      std::filesystem::remove(config);
      rig.clear_targets();
    }
  }
  EXPECT_TRUE(shm.added().empty());
}

TEST(GatewayLoopbackTest, StarvesWhenTheServerIsKilledAndRecoversWhenItRestarts) {
  const ShmSnapshot shm;
  const DomainLease domain;
  std::string port;
  auto server = start_server({"--latency-ms", "20", "--jitter-ms", "5"}, "0", port);
  const std::string config = write_config(port, "  ensemble:\n    hold_after_s: 0.3\n");
  {
    auto gateway = start_gateway(domain, config);
    Rig rig(domain.id());
    ASSERT_TRUE(wait_until([&] { return rig.counter("chunks_received") >= 5; }, 30.0)) << gateway->stderr_text();
    server->kill();
    server.reset();
    // The chunks in hand cover 40 steps (1.6 s); then the gateway starves and holds.
    EXPECT_TRUE(wait_until([&] { return rig.counter("hold_ticks") >= 3; }, 10.0));
    EXPECT_GT(rig.counter("starved_ticks"), 0U);
    const uint64_t before = rig.counter("chunks_received");
    std::string same;
    server = start_server({"--latency-ms", "20"}, port, same);
    EXPECT_TRUE(wait_until([&] { return rig.counter("reconnects") >= 1 && rig.counter("chunks_received") > before + 3; }, 15.0))
        << gateway->stderr_text();
    rig.clear_targets();
    EXPECT_TRUE(wait_until([&] {
      const auto t = rig.targets();
      return !t.empty() && t.back().contributing_chunks() > 0;
    }, 5.0));
    EXPECT_EQ(gateway->terminate(10.0), 0);
  }
  server->terminate(5.0);
  std::filesystem::remove(config);
  EXPECT_TRUE(shm.added().empty());
}

}  // namespace
}  // namespace egomi::gateway
