// UsHistogram and PeriodStats on synthetic values (no clock involved).
#include <gtest/gtest.h>

#include "teleop/runtime/period_stats.hpp"
#include "teleop/runtime/us_histogram.hpp"

namespace teleop::runtime {
namespace {

TEST(UsHistogram, QuantilesOfAUniformSetOnTheFineGrid) {
  UsHistogram h;
  for (int us = 1; us <= 1000; ++us) h.add_ns(us * 1000LL - 500);  // 0.5, 1.5, ..., 999.5 us
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_NEAR(h.quantile_us(0.5), 500.0, 1.0);
  EXPECT_NEAR(h.quantile_us(0.99), 990.0, 1.0);
  EXPECT_NEAR(h.quantile_us(0.999), 999.0, 1.0);
  EXPECT_NEAR(h.max_us(), 999.5, 1e-9);
  EXPECT_NEAR(h.min_us(), 0.5, 1e-9);
  EXPECT_NEAR(h.mean_us(), 500.0, 1e-9);
  EXPECT_LE(h.quantile_us(1.0), h.max_us());
}

TEST(UsHistogram, CoarseRangeOverflowAndNegatives) {
  UsHistogram h;
  h.add_ns(-5000);               // clamped to 0
  h.add_ns(25'000'000);          // 25 ms: coarse bins of 100 us
  h.add_ns(5'000'000'000LL);     // 5 s: overflow bin
  EXPECT_EQ(h.negatives(), 1u);
  EXPECT_EQ(h.count(), 3u);
  EXPECT_LE(h.quantile_us(0.3), 1.0);  // rank 1 of 3
  EXPECT_NEAR(h.quantile_us(0.5), 25000.0, 100.0);
  EXPECT_DOUBLE_EQ(h.quantile_us(1.0), 5e6);  // capped at the exact max
  EXPECT_DOUBLE_EQ(h.max_us(), 5e6);
}

TEST(UsHistogram, EmptyIsZero) {
  UsHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.quantile_us(0.5), 0.0);
  EXPECT_EQ(h.max_us(), 0.0);
  EXPECT_EQ(h.mean_us(), 0.0);
}

TEST(PeriodStats, PeriodsLatenessAndStallsFromWakeTimes) {
  PeriodStats s;
  const std::int64_t ms = 1'000'000;
  std::int64_t wake = 0;
  for (int k = 0; k < 100; ++k) {
    const std::int64_t deadline = k * ms;
    wake = deadline + 50'000;         // 50 us late
    if (k == 40) wake = deadline + 15 * ms;  // one stall of 15 ms ...
    if (k > 40 && k < 56) wake = 55 * ms + (k - 40) * 10'000;  // ... then 15 ticks back to back
    s.add_wake(deadline, wake);
    s.add_work(wake, wake + 20'000);
  }
  EXPECT_EQ(s.period().count(), 99u);
  EXPECT_EQ(s.lateness().count(), 100u);
  EXPECT_EQ(s.stalls(), 1u);  // one stall, however many ticks it delayed
  EXPECT_NEAR(s.lateness().quantile_us(0.5), 51.0, 1.0);
  EXPECT_GE(s.lateness().max_us(), 15000.0);
  EXPECT_NEAR(s.work().quantile_us(0.5), 21.0, 1.0);
  const auto j = PeriodStats::summary_json(s.period());
  for (const char* k : {"median", "p99", "p99_9", "max", "mean", "count"}) EXPECT_TRUE(j.contains(k)) << k;
}

}  // namespace
}  // namespace teleop::runtime
