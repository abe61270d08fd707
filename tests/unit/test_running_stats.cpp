// RunningStats: streaming count/mean/min/max/rms/variance against direct two-pass computation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "teleop/util/running_stats.hpp"

namespace teleop {
namespace {

TEST(running_stats, EmptyHasNoStatistics) {
  RunningStats s;
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.nan_count(), 0u);
  EXPECT_TRUE(std::isnan(s.mean()));
  EXPECT_TRUE(std::isnan(s.min()));
  EXPECT_TRUE(std::isnan(s.max()));
  EXPECT_TRUE(std::isnan(s.rms()));
  EXPECT_TRUE(std::isnan(s.variance()));
}

TEST(running_stats, MatchesTwoPassComputationOnRandomData) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(-3.0, 2.5);
  std::vector<double> x(100'000);
  for (auto& v : x) v = g(rng);
  RunningStats s;
  for (double v : x) s.add(v);
  double sum = 0.0, sq = 0.0, mn = x[0], mx = x[0];
  for (double v : x) {
    sum += v;
    sq += v * v;
    mn = std::min(mn, v);
    mx = std::max(mx, v);
  }
  const double mean = sum / x.size();
  double dev = 0.0;
  for (double v : x) dev += (v - mean) * (v - mean);
  EXPECT_EQ(s.count(), x.size());
  EXPECT_NEAR(s.mean(), mean, 1e-10);
  EXPECT_NEAR(s.rms(), std::sqrt(sq / x.size()), 1e-10);
  EXPECT_NEAR(s.variance(), dev / x.size(), 1e-9);
  EXPECT_NEAR(s.stddev(), std::sqrt(dev / x.size()), 1e-9);
  EXPECT_EQ(s.min(), mn);
  EXPECT_EQ(s.max(), mx);
}

TEST(running_stats, SmallExactCases) {
  RunningStats s;
  s.add(3.0);
  s.add(-4.0);
  EXPECT_DOUBLE_EQ(s.mean(), -0.5);
  EXPECT_DOUBLE_EQ(s.rms(), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.variance(), 12.25);
  EXPECT_EQ(s.min(), -4.0);
  EXPECT_EQ(s.max(), 3.0);
}

TEST(running_stats, VarianceStaysAccurateWithALargeOffset) {
  // 1e9 + {1, 2, 3, 4}: population variance 1.25; a naive sum-of-squares formula loses it.
  RunningStats s;
  for (double v : {1.0, 2.0, 3.0, 4.0}) s.add(1e9 + v);
  EXPECT_NEAR(s.variance(), 1.25, 1e-6);
  EXPECT_DOUBLE_EQ(s.mean(), 1e9 + 2.5);
}

TEST(running_stats, NaNIsIgnoredAndCounted) {
  RunningStats s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.add(nan);
  s.add(1.0);
  s.add(nan);
  s.add(3.0);
  EXPECT_EQ(s.count(), 2u);
  EXPECT_EQ(s.nan_count(), 2u);
  EXPECT_DOUBLE_EQ(s.mean(), 2.0);
  EXPECT_EQ(s.min(), 1.0);
  EXPECT_EQ(s.max(), 3.0);
  EXPECT_DOUBLE_EQ(s.rms(), std::sqrt(5.0));
}

TEST(running_stats, ResetForgetsEverything) {
  RunningStats s;
  s.add(5.0);
  s.add(std::numeric_limits<double>::quiet_NaN());
  s.reset();
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.nan_count(), 0u);
  EXPECT_TRUE(std::isnan(s.mean()));
  s.add(-2.0);
  EXPECT_EQ(s.min(), -2.0);
  EXPECT_EQ(s.max(), -2.0);
}

}  // namespace
}  // namespace teleop
