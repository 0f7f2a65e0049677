// The minimum-RTT clock-offset filter on synthetic exchanges: exact for symmetric delays,
// within rtt_min / 2 under asymmetric jitter (where the mean of all exchanges is biased by
// the jitter), a window that forgets, and rejected samples. Fixed seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "capture_svc/vr/clock_offset_estimator.hpp"

namespace egomi::capture {
namespace {

constexpr int64_t kOffset_ns = 1'700'000'000'000'000'000;  // host minus page

// One exchange sent at host time t0 with the given one-way delays.
struct Exchange {
  int64_t t0_ns;
  double t_page_ms;
  int64_t t2_ns;
};
Exchange exchange(int64_t t0_ns, int64_t out_ns, int64_t back_ns, int64_t offset_ns = kOffset_ns) {
  const int64_t t1_host_ns = t0_ns + out_ns;
  return {t0_ns, static_cast<double>(t1_host_ns - offset_ns) * 1e-6, t1_host_ns + back_ns};
}

TEST(ClockOffset, NoEstimateBeforeTheFirstExchange) {
  const ClockOffsetEstimator e;
  EXPECT_FALSE(e.has_estimate());
  EXPECT_EQ(e.offset_ns(), 0);
}

TEST(ClockOffset, SymmetricDelaysGiveTheOffset) {
  ClockOffsetEstimator e;
  const Exchange x = exchange(kOffset_ns + 5'000'000'000, 2'000'000, 2'000'000);
  ASSERT_TRUE(e.add(x.t0_ns, x.t_page_ms, x.t2_ns));
  // The page time goes through a double in ms: sub-microsecond rounding at most.
  EXPECT_NEAR(static_cast<double>(e.offset_ns() - kOffset_ns), 0.0, 1000.0);
  EXPECT_EQ(e.rtt_ns(), 4'000'000);
  EXPECT_NEAR(static_cast<double>(e.to_host_ns(5000.0) - (kOffset_ns + 5'000'000'000)), 0.0, 1000.0);
}

TEST(ClockOffset, MinimumRttFilterBeatsTheMeanUnderAsymmetricJitter) {
  std::mt19937 rng(12345);
  std::exponential_distribution<double> jitter_ms(1.0 / 8.0);  // mean 8 ms, return path only
  ClockOffsetEstimator e(32);
  double mean_error_ns = 0.0;
  int64_t t0 = kOffset_ns + 1'000'000'000;
  for (int i = 0; i < 32; ++i) {
    const int64_t back = 1'500'000 + static_cast<int64_t>(jitter_ms(rng) * 1e6);
    const Exchange x = exchange(t0, 1'500'000, back);
    ASSERT_TRUE(e.add(x.t0_ns, x.t_page_ms, x.t2_ns));
    const int64_t naive = x.t0_ns + (x.t2_ns - x.t0_ns) / 2 - std::llround(x.t_page_ms * 1e6);
    mean_error_ns += static_cast<double>(naive - kOffset_ns) / 32.0;
    t0 += 500'000'000;
  }
  const double error_ns = static_cast<double>(e.offset_ns() - kOffset_ns);
  EXPECT_LE(std::abs(error_ns), static_cast<double>(e.rtt_ns()) / 2.0) << "seed 12345";
  EXPECT_LT(std::abs(error_ns), 1.0e6) << "seed 12345: min-RTT error above 1 ms";
  EXPECT_GT(mean_error_ns, 2.0e6) << "seed 12345: the jitter should bias the plain mean";
  EXPECT_LT(std::abs(error_ns), mean_error_ns / 2.0);
}

TEST(ClockOffset, JitterInBothDirectionsStaysWithinHalfTheMinimumRtt) {
  std::mt19937 rng(99);
  std::exponential_distribution<double> jitter_ms(1.0 / 5.0);
  ClockOffsetEstimator e(16);
  int64_t t0 = kOffset_ns;
  for (int i = 0; i < 200; ++i) {
    const Exchange x = exchange(t0, 800'000 + static_cast<int64_t>(jitter_ms(rng) * 1e6),
                                1'200'000 + static_cast<int64_t>(3.0 * jitter_ms(rng) * 1e6));
    ASSERT_TRUE(e.add(x.t0_ns, x.t_page_ms, x.t2_ns));
    EXPECT_EQ(e.size(), std::min<std::size_t>(i + 1, 16));
    EXPECT_LE(std::abs(static_cast<double>(e.offset_ns() - kOffset_ns)), static_cast<double>(e.rtt_ns()) / 2.0 + 1000.0)
        << "seed 99, exchange " << i;
    t0 += 500'000'000;
  }
}

TEST(ClockOffset, TheWindowForgetsOldExchanges) {
  ClockOffsetEstimator e(4);
  // A very good exchange with offset A, then four worse ones with offset B: A is forgotten.
  const int64_t a = kOffset_ns;
  const int64_t b = kOffset_ns + 50'000'000;
  Exchange x = exchange(a + 1'000'000'000, 100'000, 100'000, a);
  ASSERT_TRUE(e.add(x.t0_ns, x.t_page_ms, x.t2_ns));
  EXPECT_NEAR(static_cast<double>(e.offset_ns() - a), 0.0, 1000.0);
  for (int i = 0; i < 3; ++i) {
    x = exchange(a + 2'000'000'000 + i * 1'000'000'000LL, 3'000'000, 3'000'000, b);
    ASSERT_TRUE(e.add(x.t0_ns, x.t_page_ms, x.t2_ns));
    EXPECT_NEAR(static_cast<double>(e.offset_ns() - a), 0.0, 1000.0) << "the good exchange is still in the window";
  }
  x = exchange(a + 9'000'000'000, 3'000'000, 3'000'000, b);
  ASSERT_TRUE(e.add(x.t0_ns, x.t_page_ms, x.t2_ns));
  EXPECT_NEAR(static_cast<double>(e.offset_ns() - b), 0.0, 1000.0);
  e.reset();
  EXPECT_FALSE(e.has_estimate());
}

TEST(ClockOffset, RejectsNegativeRoundTripsAndNonFinitePageTimes) {
  ClockOffsetEstimator e;
  EXPECT_FALSE(e.add(2'000, 1.0, 1'000));
  EXPECT_FALSE(e.add(1'000, std::nan(""), 2'000));
  EXPECT_FALSE(e.add(1'000, INFINITY, 2'000));
  EXPECT_FALSE(e.has_estimate());
}

}  // namespace
}  // namespace egomi::capture
