// DDS loopback integration tests between real processes: every topic type crosses intact in
// both directions, a killed publisher is noticed through the deadline QoS within two
// deadline periods, and nothing is left in /dev/shm.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>

#include "services/dds/reader.hpp"
#include "services/dds/writer.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"
#include "tests/support/message_type_list.hpp"

namespace egomi::testing {
namespace {

namespace msg = egomi::msg;
using dds::Participant;
using dds::QosProfile;

template <class T>
std::string short_type_name() {
  const std::string full = typename dds::PubSubTypeOf<T>::type().getName();
  return full.substr(full.rfind(':') + 1);
}

template <class T>
QosProfile qos_for() {
  if constexpr (std::is_same_v<T, msg::ImageVga> || std::is_same_v<T, msg::ImageHd> ||
                std::is_same_v<T, msg::KeyframeSet>) {
    return QosProfile::kImage;
  } else {
    return QosProfile::kSensor;
  }
}

std::string qos_arg(QosProfile qos) { return qos == QosProfile::kImage ? "image" : "sensor"; }

template <class T>
class TopicTypeTest : public ::testing::Test {};

TYPED_TEST_SUITE(TopicTypeTest, AllMessageTypes);

TYPED_TEST(TopicTypeTest, CrossesFromAnotherProcessIntact) {
  using T = TypeParam;
  const ShmSnapshot shm;
  const DomainLease domain;
  const std::string name = short_type_name<T>();
  const uint32_t seed = 7;
  {
    Process peer(project_binary("egomi_test_peer"),
                 {"--domain", domain.str(), "--publish", name, "--topic", "probe/" + name,
                  "--seed", std::to_string(seed), "--qos", qos_arg(qos_for<T>())});
    const auto expected = std::make_unique<T>(make_sample<T>(seed));
    std::atomic<int> intact{0};
    std::atomic<int> corrupt{0};
    {
      auto participant = Participant::create(localhost_options(domain.id(), "test"));
      dds::Reader<T> reader(participant, "probe/" + name, qos_for<T>(),
                            [&](const T& sample, const dds::SampleMeta&) {
                              (sample == *expected ? intact : corrupt)++;
                            });
      ASSERT_TRUE(wait_until([&] { return intact >= 3; }, 15.0))
          << "received " << intact << " intact, " << corrupt << " corrupt\n"
          << peer.stderr_text();
    }
    EXPECT_EQ(corrupt, 0);
    EXPECT_EQ(peer.terminate(10.0), std::optional<int>(0)) << peer.stderr_text();
  }
  EXPECT_EQ(shm.added(), std::vector<std::string>{}) << "left in /dev/shm after a clean stop";
}

TYPED_TEST(TopicTypeTest, CrossesToAnotherProcessIntact) {
  using T = TypeParam;
  const ShmSnapshot shm;
  const DomainLease domain;
  const std::string name = short_type_name<T>();
  const uint32_t seed = 11;
  {
    Process peer(project_binary("egomi_test_peer"),
                 {"--domain", domain.str(), "--check", name, "--topic", "probe/" + name,
                  "--seed", std::to_string(seed), "--qos", qos_arg(qos_for<T>())});
    {
      auto participant = Participant::create(localhost_options(domain.id(), "test"));
      dds::Writer<T> writer(participant, "probe/" + name, qos_for<T>());
      const auto sample = std::make_unique<T>(make_sample<T>(seed));
      ASSERT_TRUE(writer.wait_for_readers(1, 15.0)) << peer.stderr_text();
      ASSERT_TRUE(wait_until(
          [&] {
            writer.write(*sample);
            return peer.stdout_text().find("intact 3\n") != std::string::npos;
          },
          15.0, 0.02))
          << peer.stdout_text() << peer.stderr_text();
    }
    EXPECT_EQ(peer.stdout_text().find("corrupt"), std::string::npos) << peer.stdout_text();
    EXPECT_EQ(peer.terminate(10.0), std::optional<int>(0)) << peer.stderr_text();
  }
  EXPECT_EQ(shm.added(), std::vector<std::string>{}) << "left in /dev/shm after a clean stop";
}

TEST(LatchedTest, ALateReaderGetsTheLastSampleOfALatchedTopic) {
  const ShmSnapshot shm;
  const DomainLease domain;
  {
    Process peer(project_binary("egomi_test_peer"),
                 {"--domain", domain.str(), "--publish", "EStop", "--topic", "system/estop",
                  "--qos", "latched", "--count", "1", "--seed", "5"});
    ASSERT_TRUE(peer.wait_for_output("published 1\n", 15.0)) << peer.stderr_text();
    // The reader joins after the only sample was written.
    const auto expected = make_sample<msg::EStop>(5);
    std::atomic<int> intact{0};
    {
      auto participant = Participant::create(localhost_options(domain.id(), "test"));
      dds::Reader<msg::EStop> reader(participant, "system/estop", QosProfile::kLatched,
                                     [&](const msg::EStop& m, const dds::SampleMeta&) {
                                       if (m == expected) ++intact;
                                     });
      EXPECT_TRUE(wait_until([&] { return intact == 1; }, 15.0));
    }
    EXPECT_EQ(peer.terminate(10.0), std::optional<int>(0)) << peer.stderr_text();
  }
  EXPECT_EQ(shm.added(), std::vector<std::string>{});
}

TEST(DeadlineTest, KilledPublisherIsNoticedWithinTwoDeadlinePeriods) {
  const ShmSnapshot shm;
  const DomainLease domain;
  const double deadline_s = 0.2;
  {
    Process peer(project_binary("egomi_test_peer"),
                 {"--domain", domain.str(), "--publish", "EeState", "--topic", "state/ee",
                  "--rate-hz", "50", "--deadline-s", std::to_string(deadline_s), "--qos",
                  "command"});
    std::atomic<int> received{0};
    std::atomic<int64_t> missed_at_ns{0};
    auto participant = Participant::create(localhost_options(domain.id(), "test"));
    dds::ReaderCallbacks callbacks;
    callbacks.on_deadline_missed = [&](uint64_t) {
      int64_t zero = 0;
      missed_at_ns.compare_exchange_strong(
          zero, std::chrono::steady_clock::now().time_since_epoch().count());
    };
    {
      dds::Reader<msg::EeState> reader(
          participant, "state/ee", QosProfile::kCommand,
          [&](const msg::EeState&, const dds::SampleMeta&) { ++received; }, {deadline_s},
          callbacks);
      ASSERT_TRUE(wait_until([&] { return received >= 20; }, 15.0)) << peer.stderr_text();
      EXPECT_EQ(missed_at_ns.load(), 0) << "deadline missed while the publisher was alive";
      missed_at_ns = 0;
      const auto killed_at = std::chrono::steady_clock::now();
      peer.kill();
      ASSERT_TRUE(wait_until([&] { return missed_at_ns.load() != 0; }, 5.0));
      const double detected_after_s =
          std::chrono::duration<double>(
              std::chrono::steady_clock::duration(missed_at_ns.load()) -
              killed_at.time_since_epoch())
              .count();
      EXPECT_LE(detected_after_s, 2 * deadline_s);
    }
  }
  // A SIGKILLed process cannot clean up: the harness removes what it left.
  shm.remove_added();
  EXPECT_EQ(shm.added(), std::vector<std::string>{});
}

}  // namespace
}  // namespace egomi::testing
