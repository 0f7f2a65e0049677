// What systemd and operators rely on from every service: READY=1 once up, WATCHDOG=1 pings
// only while its loops run (a hung loop stops them, so systemd restarts the service),
// STOPPING=1 on SIGTERM, and a Health message on the health topic at 1 Hz.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <vector>

#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"
#include "tests/support/sample_messages.hpp"
#include "services/dds/writer.hpp"

namespace egomi::testing {
namespace {

using Clock = std::chrono::steady_clock;

// A NOTIFY_SOCKET as systemd provides it: a unix datagram socket that records messages.
class NotifySocket {
 public:
  NotifySocket() {
    path_ = (std::filesystem::temp_directory_path() /
             ("egomi-notify-" + std::to_string(getpid()) + ".sock")).string();
    std::filesystem::remove(path_);
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", path_.c_str());
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      throw std::runtime_error(std::string("bind notify socket: ") + std::strerror(errno));
    }
  }
  ~NotifySocket() {
    close(fd_);
    std::filesystem::remove(path_);
  }
  const std::string& path() const { return path_; }

  struct Message {
    Clock::time_point at;
    std::string text;
  };
  // Receives for up to timeout_s and appends what arrived.
  void receive_for(double timeout_s, std::vector<Message>& out) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      const auto left_ms = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
      if (poll(&p, 1, static_cast<int>(std::max<int64_t>(left_ms.count(), 0))) <= 0) continue;
      char buf[512];
      const ssize_t n = recv(fd_, buf, sizeof(buf), 0);
      if (n > 0) out.push_back({Clock::now(), std::string(buf, static_cast<std::size_t>(n))});
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
};

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

TEST(SystemdTest, ReadyThenWatchdogPingsThatStopWhenTheLoopHangsThenStopping) {
  const ShmSnapshot shm;
  const DomainLease domain;
  NotifySocket notify;
  std::vector<NotifySocket::Message> got;
  {
    Process peer(project_binary("egomi_test_peer"),
                 {"--domain", domain.str(), "--publish", "EStop", "--topic", "x",
                  "--stall-after-s", "1.5"},
                 {{"NOTIFY_SOCKET", notify.path()}, {"WATCHDOG_USEC", "400000"}});
    notify.receive_for(4.0, got);
    peer.terminate(10.0);
    notify.receive_for(0.5, got);
  }
  auto ready = std::find_if(got.begin(), got.end(), [](auto& m) { return m.text == "READY=1"; });
  ASSERT_NE(ready, got.end()) << "no READY=1";
  std::vector<double> pings_s;  // since READY
  for (const auto& m : got) {
    if (m.text == "WATCHDOG=1") pings_s.push_back(seconds_between(ready->at, m.at));
  }
  // WatchdogSec 0.4 s: pinged at least every 0.2 s while the loop runs (first 1.5 s) ...
  const auto before_stall = std::count_if(pings_s.begin(), pings_s.end(), [](double t) { return t > 0 && t < 1.2; });
  EXPECT_GE(before_stall, 4) << "too few watchdog pings while healthy";
  // ... and never once the loop has been stalled for longer than its 0.5 s stall limit.
  const auto after_stall = std::count_if(pings_s.begin(), pings_s.end(), [](double t) { return t > 2.6 && t < 3.8; });
  EXPECT_EQ(after_stall, 0) << "watchdog still pinged although the loop hung";
  EXPECT_TRUE(std::any_of(got.begin(), got.end(), [](auto& m) { return m.text == "STOPPING=1"; }));
  EXPECT_EQ(shm.added(), std::vector<std::string>{});
}

TEST(HealthTest, EveryServicePublishesItsStateAndLoopsAtOneHertz) {
  const ShmSnapshot shm;
  const DomainLease domain;
  {
    Process peer(project_binary("egomi_test_peer"),
                 {"--domain", domain.str(), "--publish", "EStop", "--topic", "x"});
    std::mutex mutex;
    std::vector<msg::Health> seen;
    auto participant = dds::Participant::create(localhost_options(domain.id(), "test"));
    {
      dds::Reader<msg::Health> reader(participant, std::string(dds::topics::kHealth),
                                      dds::QosProfile::kSensor,
                                      [&](const msg::Health& h, const dds::SampleMeta&) {
                                        std::lock_guard lock(mutex);
                                        seen.push_back(h);
                                      });
      ASSERT_TRUE(wait_until(
          [&] {
            std::lock_guard lock(mutex);
            return seen.size() >= 3 && !seen.back().loops().empty() &&
                   seen.back().loops()[0].iterations() > 0;
          },
          10.0))
          << peer.stderr_text();
    }
    std::lock_guard lock(mutex);
    const msg::Health& h = seen.back();
    EXPECT_EQ(h.service().to_string(), "test_peer");
    EXPECT_EQ(h.state(), msg::LIFECYCLE_ACTIVE);
    EXPECT_EQ(h.pid(), peer.pid());
    EXPECT_EQ(h.loops()[0].name().to_string(), "publish");
    EXPECT_FLOAT_EQ(h.loops()[0].target_rate_hz(), 50.0f);
    // One message per second (plus one extra when the service turns ACTIVE, early on).
    const double span_s =
        static_cast<double>(seen.back().stamp_ns() - seen[seen.size() - 2].stamp_ns()) * 1e-9;
    EXPECT_NEAR(span_s, 1.0, 0.3);
    EXPECT_EQ(peer.terminate(10.0), std::optional<int>(0));
  }
  EXPECT_EQ(shm.added(), std::vector<std::string>{});
}

TEST(HealthTest, RejectedInputIsCountedByReasonAndTheServiceCarriesOn) {
  const ShmSnapshot shm;
  const DomainLease domain;
  {
    // The peer expects the sample of seed 2; this test sends seed 3: every sample is wrong.
    Process peer(project_binary("egomi_test_peer"),
                 {"--domain", domain.str(), "--check", "EStop", "--topic", "x", "--seed", "2"});
    auto participant = dds::Participant::create(localhost_options(domain.id(), "test"));
    std::atomic<uint64_t> mismatches{0};
    dds::Reader<msg::Health> health(participant, std::string(dds::topics::kHealth),
                                    dds::QosProfile::kSensor,
                                    [&](const msg::Health& h, const dds::SampleMeta&) {
                                      for (const auto& e : h.errors()) {
                                        if (e.reason().to_string() == "sample_mismatch") {
                                          mismatches = e.count();
                                        }
                                      }
                                    });
    dds::Writer<msg::EStop> writer(participant, "x", dds::QosProfile::kSensor);
    const auto wrong = make_sample<msg::EStop>(3);
    ASSERT_TRUE(writer.wait_for_readers(1, 15.0)) << peer.stderr_text();
    ASSERT_TRUE(wait_until(
        [&] {
          writer.write(wrong);
          return mismatches >= 5;
        },
        15.0, 0.02))
        << peer.stderr_text();
    EXPECT_TRUE(peer.running());
    // The peer exits 1 because it saw corrupt samples: a deliberate verdict, not a crash.
    EXPECT_EQ(peer.terminate(10.0), std::optional<int>(1));
  }
  EXPECT_EQ(shm.added(), std::vector<std::string>{});
}

}  // namespace
}  // namespace egomi::testing
