// LoopMonitor and ErrorCounters: the statistics the health topic reports.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "services/core/clock.hpp"
#include "services/core/error_counters.hpp"
#include "services/core/loop_monitor.hpp"

namespace egomi {
namespace {

TEST(LoopMonitorTest, PercentilesComeFromTheWindowAndResetPerSnapshot) {
  LoopMonitor m("control", 0.0, 0.0);
  for (int i = 1; i <= 100; ++i) m.record(i * 1e-3);  // 1..100 ms
  const LoopSnapshot s = m.snapshot();
  EXPECT_EQ(s.iterations, 100u);
  EXPECT_NEAR(s.latency_p50_ms, 50.0, 1.0);
  EXPECT_NEAR(s.latency_p99_ms, 99.0, 1.0);
  EXPECT_DOUBLE_EQ(s.latency_max_ms, 100.0);
  const LoopSnapshot empty = m.snapshot();
  EXPECT_EQ(empty.iterations, 100u);
  EXPECT_EQ(empty.latency_max_ms, 0.0);
}

TEST(LoopMonitorTest, WindowKeepsTheNewestSamplesWhenFull) {
  LoopMonitor m("control", 0.0, 0.0, 10);
  for (int i = 0; i < 10; ++i) m.record(1.0);
  for (int i = 0; i < 10; ++i) m.record(2e-3);
  EXPECT_DOUBLE_EQ(m.snapshot().latency_max_ms, 2.0);
}

TEST(LoopMonitorTest, StalledOnlyAfterTheStallTimeWithoutIterations) {
  LoopMonitor m("control", 100.0, 0.05);
  m.record(0.0);
  const int64_t now = monotonic_ns();
  EXPECT_FALSE(m.stalled(now));
  EXPECT_TRUE(m.stalled(now + 100'000'000));
}

TEST(ErrorCountersTest, CountsByReasonFromManyThreads) {
  ErrorCounters c;
  auto& nan = c.counter("nan_target");
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) {
        nan.increment();
        c.count("chunk_shape");
      }
    });
  }
  for (auto& t : threads) t.join();
  const auto snap = c.snapshot();
  ASSERT_EQ(snap.size(), 2u);
  EXPECT_EQ(snap[0], (std::pair<std::string, uint64_t>{"nan_target", 4000}));
  EXPECT_EQ(snap[1], (std::pair<std::string, uint64_t>{"chunk_shape", 4000}));
}

}  // namespace
}  // namespace egomi
