// UsHistogram and PeriodStats on synthetic values (no clock involved).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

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

TEST(UsHistogram, SecondsQuantilesBracketExactOrderStatistics) {
  std::mt19937_64 rng(3);
  std::exponential_distribution<double> d(1.0 / 300e-6);  // mean 300 us, tail into the coarse bins
  std::vector<double> xs;
  UsHistogram h;
  for (int i = 0; i < 20000; ++i) {
    const double x = d(rng);
    xs.push_back(x);
    h.add_s(x);
  }
  std::sort(xs.begin(), xs.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const double exact_us = xs[static_cast<std::size_t>(std::ceil(q * xs.size())) - 1] * 1e6;
    const double got = h.quantile_us(q);
    const double resolution = exact_us < 10000.0 ? 1.0 : 100.0;
    EXPECT_GE(got, exact_us - 1e-9) << q;  // upper bin edge
    EXPECT_LE(got, exact_us + resolution) << q;
  }
  EXPECT_NEAR(h.max_us(), xs.back() * 1e6, 1e-3);  // add_s rounds to the ns
  double sum = 0;
  for (double x : xs) sum += x;
  EXPECT_NEAR(h.mean_us(), sum / xs.size() * 1e6, 1e-3);
  EXPECT_EQ(h.count(), xs.size());
}

TEST(UsHistogram, SecondsNegativeAndHugeValuesAreCountedNotLost) {
  UsHistogram h;
  h.add_s(-1e-3);
  h.add_s(5.0);  // beyond the 1 s range: last bin, exact max kept
  EXPECT_EQ(h.negatives(), 1u);
  EXPECT_EQ(h.count(), 2u);
  EXPECT_DOUBLE_EQ(h.max_us(), 5e6);
  EXPECT_DOUBLE_EQ(h.quantile_us(1.0), 5e6);
  EXPECT_LE(h.quantile_us(0.5), 1.0);
  EXPECT_EQ(UsHistogram().quantile_us(0.5), 0.0);
}

TEST(UsHistogram, LogBinsHoldEachValueBetweenTheirEdges) {
  // One value at the geometric middle of every log bin from 1 us to 1 s, plus one below and one above.
  UsHistogram h;
  const int n = UsHistogram::kLogBins;
  h.add_ns(400);                // 0.4 us: bin 0
  h.add_ns(3'000'000'000LL);    // 3 s: the last bin
  for (int b = 1; b < n - 1; ++b) {
    const double mid_us = std::sqrt(UsHistogram::log_edge_us(b) * UsHistogram::log_edge_us(b + 1));
    h.add_ns(static_cast<std::int64_t>(mid_us * 1000.0));
  }
  for (int b = 0; b < n; ++b) EXPECT_EQ(h.log_count(b), 1u) << b;
  // The edges: 0, then 10 per decade from 1 us, the last at 1 s.
  EXPECT_EQ(UsHistogram::log_edge_us(0), 0.0);
  EXPECT_DOUBLE_EQ(UsHistogram::log_edge_us(1), 1.0);
  EXPECT_NEAR(UsHistogram::log_edge_us(11), 10.0, 1e-9);
  EXPECT_NEAR(UsHistogram::log_edge_us(n - 1), 1e6, 1e-6);
  const auto j = h.log_bins_json();
  ASSERT_EQ(j["counts"].size(), static_cast<std::size_t>(n));
  ASSERT_EQ(j["edges_us"].size(), static_cast<std::size_t>(n));
  std::uint64_t total = 0;
  for (const auto& c : j["counts"]) total += c.get<std::uint64_t>();
  EXPECT_EQ(total, h.count());
}

TEST(UsHistogram, LogBinEdgeValuesFallInTheUpperBin) {
  UsHistogram h;
  h.add_ns(10'000);   // exactly 10 us: bin [10, 12.6) us
  h.add_ns(9'999);    // just below: [7.9, 10) us
  EXPECT_EQ(h.log_count(11), 1u);
  EXPECT_EQ(h.log_count(10), 1u);
}

TEST(PeriodStats, PeriodErrorIsTheDistanceFromTheNominalPeriod) {
  PeriodStats s;
  s.set_nominal_ns(100'000);  // 10 kHz
  std::int64_t wake = 0;
  // periods alternate 90 us and 110 us (error 10 us), then one of 400 us (error 300 us).
  for (int k = 0; k < 1000; ++k) {
    wake += (k % 2) ? 90'000 : 110'000;
    s.add_wake(wake, wake);
  }
  wake += 400'000;
  s.add_wake(wake, wake);
  EXPECT_EQ(s.period_error().count(), 1000u);  // the first wake has no period
  EXPECT_NEAR(s.period_error().quantile_us(0.5), 10.0, 1.0);
  EXPECT_NEAR(s.period_error().max_us(), 300.0, 1e-9);
  EXPECT_EQ(s.period_error().log_count(11), 999u);  // [10, 12.6) us
  const auto j = PeriodStats::summary_json(s.period_error(), true);
  EXPECT_TRUE(j.contains("histogram"));
  EXPECT_FALSE(PeriodStats::summary_json(s.period_error()).contains("histogram"));
}

TEST(PeriodStats, NoNominalNoPeriodError) {
  PeriodStats s;
  s.add_wake(0, 0);
  s.add_wake(1000, 1000);
  EXPECT_EQ(s.period().count(), 1u);
  EXPECT_EQ(s.period_error().count(), 0u);
}

}  // namespace
}  // namespace teleop::runtime
