// LatestSampleReceiver policies and the effective-delay property of digest section 9:
// per-sample uniform delays in [0, Tmax] behind a newest-by-stamp receiver give a mean age of about
// sqrt(pi * Tmax * dt / 2), far below the requested mean Tmax / 2.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "teleop/delay/delay_line.hpp"
#include "teleop/delay/delay_process.hpp"
#include "teleop/delay/receiver.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop {
namespace {

TEST(receiver, NewestByStampDropsOlderAndDuplicateStampsAndCountsThem) {
  LatestSampleReceiver<int> rx(ReceiverPolicy::kNewestByStamp);
  EXPECT_FALSE(rx.has_value());
  const std::vector<double> stamps = {1.0, 3.0, 2.0, 3.0, 4.0, 0.5};
  const std::vector<bool> expect = {true, true, false, false, true, false};
  for (std::size_t i = 0; i < stamps.size(); ++i)
    EXPECT_EQ(rx.offer(stamps[i], static_cast<int>(i)), expect[i]) << "offer " << i;
  EXPECT_EQ(rx.accepted(), 3u);
  EXPECT_EQ(rx.dropped_stale(), 2u);
  EXPECT_EQ(rx.dropped_duplicate(), 1u);
  EXPECT_EQ(rx.stamp(), 4.0);
  EXPECT_EQ(rx.value(), 4);
  EXPECT_EQ(rx.accepted() + rx.dropped_stale() + rx.dropped_duplicate(), stamps.size());
}

TEST(receiver, LatestArrivalAcceptsEverything) {
  LatestSampleReceiver<int> rx(ReceiverPolicy::kLatestArrival);
  const std::vector<double> stamps = {1.0, 3.0, 2.0, 3.0, 4.0, 0.5};
  for (std::size_t i = 0; i < stamps.size(); ++i) EXPECT_TRUE(rx.offer(stamps[i], static_cast<int>(i)));
  EXPECT_EQ(rx.accepted(), stamps.size());
  EXPECT_EQ(rx.dropped_stale() + rx.dropped_duplicate(), 0u);
  EXPECT_EQ(rx.stamp(), 0.5);  // it may go back in time: that is the point of this policy
  EXPECT_EQ(rx.value(), 5);
}

// count_stale adds what offer() of older stamps would add, and only where they would be stale.
TEST(receiver, CountStaleAddsOlderArrivalsWithoutOfferingThem) {
  LatestSampleReceiver<int> offered, counted;
  EXPECT_THROW(counted.count_stale(1), std::logic_error);  // no sample in use: the next one is accepted
  counted.count_stale(0);
  for (auto* rx : {&offered, &counted}) rx->offer(5.0, 1);
  for (double t : {1.0, 2.0, 4.5}) offered.offer(t, 0);
  counted.count_stale(3);
  EXPECT_EQ(counted.dropped_stale(), offered.dropped_stale());
  EXPECT_EQ(counted.accepted(), offered.accepted());
  EXPECT_EQ(counted.stamp(), offered.stamp());
  LatestSampleReceiver<int> latest(ReceiverPolicy::kLatestArrival);
  latest.offer(5.0, 1);
  EXPECT_THROW(latest.count_stale(1), std::logic_error);  // it would accept them
}

TEST(receiver, AgeIsTheEffectiveDelay) {
  LatestSampleReceiver<int> rx;
  EXPECT_EQ(rx.policy(), ReceiverPolicy::kNewestByStamp);
  EXPECT_TRUE(std::isnan(rx.age(10.0)));
  rx.offer(2.25, 7);
  EXPECT_DOUBLE_EQ(rx.age(3.0), 0.75);
  EXPECT_DOUBLE_EQ(rx.age(10.0), 7.75);
}

TEST(receiver, PolicyNames) {
  EXPECT_STREQ(to_string(ReceiverPolicy::kNewestByStamp), "newest");
  EXPECT_STREQ(to_string(ReceiverPolicy::kLatestArrival), "latest_arrival");
}

struct AgeStats {
  RunningStats requested, effective;
};

/// 1 kHz stream through a uniform [0, t_max] per-sample delay line into a receiver; ages measured
/// after a warm-up of t_max.
AgeStats run_uniform_channel(ReceiverPolicy policy, double t_max, double dt, double duration) {
  DelayProcessConfig cfg;
  cfg.kind = DelayProcessConfig::Kind::kUniform;
  cfg.min_s = 0.0;
  cfg.max_s = t_max;
  DelayLine<double> line(make_delay_process(cfg, 99), 0.0, 1,
                         static_cast<std::size_t>(t_max / dt) + 200);
  LatestSampleReceiver<double> rx(policy);
  AgeStats s;
  const auto steps = static_cast<std::size_t>((t_max + duration) / dt);
  for (std::size_t i = 0; i < steps; ++i) {
    const double t = static_cast<double>(i) * dt;
    double requested = 0.0;
    line.push(t, t, i, t, &requested);
    line.release_due(t, [&](const DelayLine<double>::Entry& e) { rx.offer(e.t_send, e.payload); });
    if (t >= t_max) {
      s.requested.add(requested);
      s.effective.add(rx.age(t));
    }
  }
  return s;
}

TEST(receiver, NewestByStampTurnsLongPerSampleDelaysIntoAShortEffectiveDelay) {
  const double t_max = 2.0, dt = 1e-3;
  const AgeStats s = run_uniform_channel(ReceiverPolicy::kNewestByStamp, t_max, dt, 100.0);
  const double predicted = std::sqrt(M_PI * t_max * dt / 2.0);  // Rayleigh mean, digest section 9
  EXPECT_EQ(s.effective.nan_count(), 0u);
  EXPECT_NEAR(s.effective.mean(), predicted, 0.25 * predicted);
  EXPECT_NEAR(s.requested.mean(), t_max / 2.0, 0.02);
  EXPECT_LT(s.effective.mean(), 0.1 * s.requested.mean());
  EXPECT_LE(s.effective.max(), t_max + dt);
}

TEST(receiver, LatestArrivalSeesRoughlyTheRequestedDelay) {
  // The last-arrived sample's age is about uniform in [0, Tmax]: reordering costs the whole delay.
  const double t_max = 2.0, dt = 1e-3;
  const AgeStats s = run_uniform_channel(ReceiverPolicy::kLatestArrival, t_max, dt, 100.0);
  EXPECT_NEAR(s.effective.mean(), t_max / 2.0, 0.1);
}

}  // namespace
}  // namespace teleop
