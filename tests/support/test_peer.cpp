// egomi_test_peer: a real service process for the DDS loopback tests. It publishes the
// deterministic sample of a message type (--publish TYPE) or checks every received sample
// against it (--check TYPE), printing "intact N" / "corrupt N" lines on stdout.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <thread>

#include "services/core/clock.hpp"
#include "services/dds/service_main.hpp"
#include "tests/support/sample_messages.hpp"

namespace {

using egomi::dds::Node;
using egomi::dds::QosProfile;

class TestPeer final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    auto* group = app.add_option_group("mode");
    group->add_option("--publish", publish_type_, "message type to publish");
    group->add_option("--check", check_type_, "message type to receive and check");
    group->require_option(1);
    app.add_option("--topic", topic_, "topic name (relative)")->required();
    app.add_option("--seed", seed_, "sample seed");
    app.add_option("--rate-hz", rate_hz_, "publish rate");
    app.add_option("--deadline-s", deadline_s_, "deadline QoS period, 0 for none");
    app.add_option("--qos", qos_, "sensor, command, latched, image, image_copy");
    app.add_option("--count", count_, "publish this many samples, then idle (0: no limit)");
    app.add_option("--stall-after-s", stall_after_s_,
                   "the publish loop hangs after this long (watchdog tests), 0: never");
  }
  void configure(const egomi::config::Section&) override {}

  int run(Node& node, egomi::ShutdownSignal& shutdown) override {
    const QosProfile qos = parse_qos();
    int rc = 2;
    bool known = false;
    egomi::testing::for_each_message_type([&]<class T>(const char* name) {
      if (name == publish_type_) {
        known = true;
        rc = publish<T>(node, shutdown, qos);
      } else if (name == check_type_) {
        known = true;
        rc = check<T>(node, shutdown, qos);
      }
    });
    if (!known) spdlog::error("unknown message type '{}{}'", publish_type_, check_type_);
    return rc;
  }

 private:
  QosProfile parse_qos() const {
    if (qos_ == "command") return QosProfile::kCommand;
    if (qos_ == "latched") return QosProfile::kLatched;
    if (qos_ == "image") return QosProfile::kImage;
    if (qos_ == "image_copy") return QosProfile::kImageCopy;
    return QosProfile::kSensor;
  }

  template <class T>
  int publish(Node& node, egomi::ShutdownSignal& shutdown, QosProfile qos) {
    const auto sample = std::make_unique<T>(egomi::testing::make_sample<T>(seed_));
    auto writer = node.writer<T>(topic_, qos, {deadline_s_});
    auto& loop = node.health().add_loop("publish", rate_hz_, 0.5);
    node.ready();
    const int64_t start_ns = egomi::monotonic_ns();
    std::printf("publishing %s on %s\n", publish_type_.c_str(), writer->topic_name().c_str());
    std::fflush(stdout);
    uint64_t sent = 0;
    while (!shutdown.wait_for(1.0 / rate_hz_)) {
      const bool stalled = stall_after_s_ > 0 &&
                           egomi::ns_to_s(egomi::monotonic_ns() - start_ns) > stall_after_s_;
      if (stalled) continue;  // a hung loop: alive, but no iterations recorded
      if (count_ > 0 && sent >= count_) continue;
      if (writer->write(*sample) && ++sent == count_) {
        std::printf("published %llu\n", static_cast<unsigned long long>(sent));
        std::fflush(stdout);
      }
      loop.record(0.0);
    }
    std::printf("sent %llu\n", static_cast<unsigned long long>(sent));
    return 0;
  }

  template <class T>
  int check(Node& node, egomi::ShutdownSignal& shutdown, QosProfile qos) {
    const auto expected = std::make_unique<T>(egomi::testing::make_sample<T>(seed_));
    std::atomic<uint64_t> intact{0};
    std::atomic<uint64_t> corrupt{0};
    auto& mismatches = node.health().errors().counter("sample_mismatch");
    auto reader = node.reader<T>(topic_, qos, [&](const T& sample, const egomi::dds::SampleMeta&) {
      const bool ok = sample == *expected;
      if (!ok) mismatches.increment();  // bad input: counted on health, never fatal
      const uint64_t n = ok ? ++intact : ++corrupt;
      std::printf("%s %llu\n", ok ? "intact" : "corrupt", static_cast<unsigned long long>(n));
      std::fflush(stdout);
    });
    node.ready();
    std::printf("checking %s on %s\n", check_type_.c_str(), topic_.c_str());
    std::fflush(stdout);
    while (!shutdown.wait_for(0.1)) {
    }
    return corrupt.load() == 0 ? 0 : 1;
  }

  std::string publish_type_;
  std::string check_type_;
  std::string topic_;
  uint32_t seed_ = 1;
  double rate_hz_ = 50.0;
  double deadline_s_ = 0.0;
  double stall_after_s_ = 0.0;
  uint64_t count_ = 0;
  std::string qos_ = "sensor";
};

}  // namespace

int main(int argc, char** argv) {
  TestPeer peer;
  return egomi::dds::service_main(argc, argv, "test_peer", "EgoMI DDS test peer", peer);
}
