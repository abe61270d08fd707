// sincos_small (util/sincos_small.hpp) against glibc over its whole polynomial domain [-pi/4, pi/4]:
// 2 million uniform points and 2 million log-uniform magnitudes down to 2^-60; max ulp printed,
// <= 1 asserted. Outside the domain, and for NaN and inf, glibc's result bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "teleop/util/sincos_small.hpp"
#include "unit_shared.hpp"

namespace {
using teleop::test::ulps;

double max_ulp_over(std::mt19937_64& rng, bool log_magnitude) {
  std::uniform_real_distribution<double> u(-teleop::kSinCosSmallMax, teleop::kSinCosSmallMax), e(-60.0, -0.35);
  double worst = 0.0;
  for (int i = 0; i < 2000000; ++i) {
    double x = u(rng);
    if (log_magnitude) x = std::copysign(std::exp2(e(rng)), x);  // 2^-0.35 < pi/4
    double s, c, gs, gc;
    teleop::sincos_small(x, &s, &c);
    ::sincos(x, &gs, &gc);
    worst = std::max({worst, ulps(s, gs), ulps(c, gc)});
  }
  return worst;
}
}  // namespace

TEST(SinCosSmall, WithinOneUlpOfGlibcOnItsDomain) {
  std::mt19937_64 rng(4);
  const double uniform = max_ulp_over(rng, false), small = max_ulp_over(rng, true);
  std::printf("sincos_small vs glibc: max %.3f ulp (uniform on [-pi/4, pi/4]), %.3f ulp (|x| log-uniform)\n", uniform,
              small);
  EXPECT_LE(uniform, 1.0);
  EXPECT_LE(small, 1.0);
  // The ends of the domain and zero.
  for (double x : {teleop::kSinCosSmallMax, -teleop::kSinCosSmallMax, 0.0, -0.0, 1e-300}) {
    double s, c, gs, gc;
    teleop::sincos_small(x, &s, &c);
    ::sincos(x, &gs, &gc);
    EXPECT_LE(ulps(s, gs), 1.0) << x;
    EXPECT_LE(ulps(c, gc), 1.0) << x;
  }
}

TEST(SinCosSmall, GlibcOutsideTheDomain) {
  const double above = std::nextafter(teleop::kSinCosSmallMax, 1.0);
  EXPECT_GT(above, M_PI / 4);  // the domain ends at the last double <= pi/4
  for (double x : {above, -above, 1.0, -3.0, 100.0, 1e300, std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()}) {
    double s, c, gs, gc;
    teleop::sincos_small(x, &s, &c);
    ::sincos(x, &gs, &gc);
    if (std::isnan(gs)) {
      EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << x;
    } else {
      EXPECT_EQ(s, gs) << x;
      EXPECT_EQ(c, gc) << x;
    }
  }
}
