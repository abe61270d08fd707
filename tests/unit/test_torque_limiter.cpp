// TorqueLimiter (issue 6 §1): the bound holds for any input, values inside pass unchanged, and
// the count is the number of clamped joint-ticks. Its rate bound (libfranka's limitRate): with
// limit_rate no two consecutive commands differ by more than tau_rate_max dt, whatever the input;
// without it the commands are the clamped ones and the steps above the bound are counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "teleop/control/torque_limiter.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;

TEST(TorqueLimiter, BoundHoldsForRandomInputsIncludingNonFinite) {
  const V2 tau_max(100.0, 50.0);
  TorqueLimiter lim(tau_max);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> exponent(-3.0, 300.0), unit(-1.0, 1.0);
  std::uniform_int_distribution<int> special(0, 19);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  std::array<std::uint64_t, 2> expected{};
  for (int n = 0; n < 100000; ++n) {
    V2 in;
    for (int j = 0; j < 2; ++j) {
      const int s = special(rng);
      in(j) = s == 0 ? nan : s == 1 ? inf : s == 2 ? -inf : unit(rng) * std::pow(10.0, exponent(rng));
    }
    const V2 out = lim.limit(in);
    for (int j = 0; j < 2; ++j) {
      ASSERT_TRUE(std::isfinite(out(j))) << "in " << in(j);
      ASSERT_LE(std::fabs(out(j)), tau_max(j)) << "in " << in(j);
      if (std::isfinite(in(j)) && std::fabs(in(j)) <= tau_max(j)) {
        ASSERT_EQ(out(j), in(j));  // nothing inside the bound is touched
      } else {
        ++expected[static_cast<std::size_t>(j)];
        if (std::isfinite(in(j))) {
          ASSERT_EQ(out(j), std::copysign(tau_max(j), in(j)));  // sign kept, at the bound
        }
      }
    }
  }
  EXPECT_EQ(lim.saturated(), std::vector<std::uint64_t>(expected.begin(), expected.end()));
  EXPECT_GT(expected[0], 0u);
}

TEST(TorqueLimiter, RefusesBadLimits) {
  EXPECT_THROW(TorqueLimiter(V2(0.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(TorqueLimiter(V2(1.0, std::numeric_limits<double>::quiet_NaN())), std::invalid_argument);
  EXPECT_THROW(TorqueLimiter(V2(1.0, 1.0), V2(0.0, 1.0), true, 1e-3), std::invalid_argument);
  EXPECT_THROW(TorqueLimiter(V2(1.0, 1.0), V2(1.0, std::numeric_limits<double>::quiet_NaN()), true, 1e-3),
               std::invalid_argument);
  EXPECT_THROW(TorqueLimiter(V2(1.0, 1.0), V2(1.0, 1.0), true, 0.0), std::invalid_argument);
  EXPECT_THROW(TorqueLimiter(V2(1.0, 1.0), Vec<3>(1.0, 1.0, 1.0), true, 1e-3), std::invalid_argument);
}

// Random inputs, NaN and infinities among them, 2 and 7 joints (the n = 2 fast path and the loop):
// each command lies in [-tau_max, tau_max] and within tau_rate_max dt of the one before; the count
// of rate_over is that of the clamped values that stepped further, recomputed here on the side.
template <int N>
void check_rate_bound_holds(std::uint64_t seed) {
  using V = Vec<N>;
  const double dt = 1e-3;
  V tau_max, rate;
  for (int j = 0; j < N; ++j) {
    tau_max(j) = 10.0 + 10.0 * j;
    rate(j) = 1000.0 + 500.0 * j;  // N m/s: steps of 1-4 N m
  }
  TorqueLimiter lim(tau_max, rate, true, dt);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> special(0, 29);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::uint64_t> over(N, 0);
  V last = V::Zero(), seen = V::Zero();
  for (int k = 0; k < 20000; ++k) {
    V in;
    for (int j = 0; j < N; ++j) {
      const int s = special(rng);
      // mostly small moves around the last command (inside the bound), some far jumps and specials
      in(j) = s == 0 ? nan : s == 1 ? inf : s == 2 ? -inf : s < 8 ? 3.0 * tau_max(j) * unit(rng) : last(j) + 0.8 * rate(j) * dt * unit(rng);
    }
    const V out = lim.limit(in);
    for (int j = 0; j < N; ++j) {
      ASSERT_TRUE(std::isfinite(out(j))) << "k " << k << " in " << in(j);
      ASSERT_LE(std::fabs(out(j)), tau_max(j)) << "k " << k;
      const double clamped = !std::isfinite(in(j)) ? 0.0 : std::fmax(-tau_max(j), std::fmin(tau_max(j), in(j)));
      if (k == 0) {  // the first command has no last one: the clamp alone
        ASSERT_EQ(out(j), clamped);
      } else {
        ASSERT_LE(std::fabs(out(j) - last(j)), rate(j) * dt * (1.0 + 1e-12)) << "k " << k << " joint " << j;
        if (std::fabs(clamped - last(j)) > rate(j) * dt) ++over[static_cast<std::size_t>(j)];
        else ASSERT_EQ(out(j), clamped) << "k " << k;  // within the bound: untouched
        seen(j) = std::fmax(seen(j), std::fabs(out(j) - last(j)));
      }
    }
    last = out;
  }
  EXPECT_EQ(lim.rate_over(), over);
  for (int j = 0; j < N; ++j) {
    EXPECT_GT(over[static_cast<std::size_t>(j)], 1000u);
    EXPECT_NEAR(lim.rate_seen_max()(j), seen(j) / dt, 1e-9 * rate(j));
  }
}

TEST(TorqueLimiter, RateBoundHoldsForRandomInputsTwoJoints) { check_rate_bound_holds<2>(7); }
TEST(TorqueLimiter, RateBoundHoldsForRandomInputsSevenJoints) { check_rate_bound_holds<7>(8); }

// A step from 0 to 9 N m at 1000 N m/s and 1 ms: 1 N m a tick, there in 9 ticks, then held.
TEST(TorqueLimiter, AStepBecomesARampAtTheRateBound) {
  TorqueLimiter lim(V2(100.0, 50.0), V2(1000.0, 1000.0), true, 1e-3);
  EXPECT_EQ(lim.limit(V2(0.0, 0.0)), V2(0.0, 0.0));
  for (int k = 1; k <= 12; ++k) {
    const V2 out = lim.limit(V2(9.0, -2.5));
    EXPECT_NEAR(out(0), std::fmin(k * 1.0, 9.0), 1e-12) << "tick " << k;
    EXPECT_NEAR(out(1), -std::fmin(k * 1.0, 2.5), 1e-12) << "tick " << k;
  }
  EXPECT_EQ(lim.rate_over(), (std::vector<std::uint64_t>{8, 2}));  // 9 ticks to 9 N m: 8 moved; 2.5: 2
  EXPECT_NEAR(lim.rate_seen_max()(0), 1000.0, 1e-9);
}

// Without limit_rate the commands are the clamped ones; the steps above the bound are counted and
// the largest is reported, so a user sees what a rate limit would have done.
TEST(TorqueLimiter, WithoutLimitRateStepsAreCountedNotMoved) {
  TorqueLimiter lim(V2(100.0, 50.0), V2(1000.0, 1000.0), false, 1e-3);
  EXPECT_EQ(lim.limit(V2(30.0, 0.0)), V2(30.0, 0.0));
  EXPECT_EQ(lim.limit(V2(0.0, 0.5)), V2(0.0, 0.5));  // 30 N m in one tick: passed, counted
  EXPECT_EQ(lim.limit(V2(0.9, 80.0)), V2(0.9, 50.0));  // joint 1 clamped to 50: a 49.5 step
  EXPECT_EQ(lim.rate_over(), (std::vector<std::uint64_t>{1, 1}));
  EXPECT_NEAR(lim.rate_seen_max()(0), 30000.0, 1e-6);
  EXPECT_NEAR(lim.rate_seen_max()(1), 49500.0, 1e-6);
  EXPECT_EQ(lim.saturated(), (std::vector<std::uint64_t>{0, 1}));
}

// After a tick that wrote no command the arm was under its driver's action: the next command has
// no last one, is bounded by tau_max alone and is not counted; from there on the bound holds again.
TEST(TorqueLimiter, TheFirstCommandAfterNoneIsBoundedByTauMaxAlone) {
  TorqueLimiter lim(V2(100.0, 50.0), V2(1000.0, 1000.0), true, 1e-3);
  EXPECT_EQ(lim.limit(V2(90.0, -40.0)), V2(90.0, -40.0));  // the run's first command
  EXPECT_EQ(lim.limit(V2(0.0, 0.0)), V2(89.0, -39.0));
  lim.no_command();
  EXPECT_EQ(lim.limit(V2(0.0, 0.0)), V2(0.0, 0.0));  // after none: as it is
  EXPECT_EQ(lim.limit(V2(5.0, 5.0)), V2(1.0, 1.0));
  EXPECT_EQ(lim.rate_over(), (std::vector<std::uint64_t>{2, 2}));
  EXPECT_NEAR(lim.rate_seen_max()(0), 1000.0, 1e-9);
}

}  // namespace
}  // namespace teleop

namespace teleop {
namespace {

// tau_cutoff_hz (libfranka's cutoff_frequency, its lowpassFilter): a first-order low pass
// y_k = g x_k + (1 - g) y_k-1, g = dt / (dt + 1 / (2 pi f_c)). Against the discrete transfer
// function H(z) = g / (1 - (1 - g) z^-1): a sine's steady-state amplitude is |H(e^{i w dt})|, which
// at f_c << 1 / dt is close to the continuous filter's 1 / sqrt(2); a constant passes unchanged (DC
// gain 1); the first command has no last one and passes as it is; every output stays in the bound.
TEST(TorqueLimiter, TheCutoffIsAFirstOrderLowPassFromTheLastCommand) {
  const double dt = 1e-3, fc = 10.0, pi = 3.14159265358979323846;
  const double g = dt / (dt + 1.0 / (2.0 * pi * fc));
  for (const double f : {1.0, fc, 50.0}) {
    TorqueLimiter lim(V2(100.0, 50.0), V2(1e9, 1e9), false, dt, fc);
    EXPECT_DOUBLE_EQ(lim.cutoff_gain(), g);
    EXPECT_EQ(lim.limit(V2(5.0, -3.0)), V2(5.0, -3.0));  // the first: as it is
    double peak = 0.0;
    const int ticks = static_cast<int>(std::lround(5.0 / dt));
    for (int k = 1; k <= ticks; ++k) {
      const double x = 40.0 * std::sin(2.0 * pi * f * k * dt);
      const V2 out = lim.limit(V2(x, 0.0));
      ASSERT_LE(std::fabs(out(0)), 100.0);
      if (k > ticks / 2) peak = std::fmax(peak, std::fabs(out(0)));  // after the transient (tau = 16 ms)
    }
    const double w = 2.0 * pi * f * dt;
    const double h = g / std::hypot(1.0 - (1.0 - g) * std::cos(w), (1.0 - g) * std::sin(w));
    // the largest sample of a sine sampled every w lies within a factor cos(w / 2) of its amplitude
    EXPECT_LE(peak / 40.0, h * (1.0 + 1e-9)) << "f " << f;
    EXPECT_GE(peak / 40.0, h * std::cos(w / 2.0) * (1.0 - 1e-6)) << "f " << f;
    if (f == fc) {
      EXPECT_NEAR(h, 1.0 / std::sqrt(2.0), 0.02);
    }
  }
  TorqueLimiter dc(V2(100.0, 50.0), V2(1e9, 1e9), false, dt, fc);
  V2 out;
  for (int k = 0; k < 2000; ++k) out = dc.limit(V2(-20.0, 7.0));
  EXPECT_NEAR(out(0), -20.0, 1e-9);
  EXPECT_NEAR(out(1), 7.0, 1e-9);
  EXPECT_THROW(TorqueLimiter(V2(1.0, 1.0), V2(1.0, 1.0), false, dt, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace teleop
