// TorqueLimiter (issue 6 §1): the bound holds for any input, values inside pass unchanged, and
// the count is the number of clamped joint-ticks.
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
    const V2 out = lim.saturate(in);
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
}

}  // namespace
}  // namespace teleop
