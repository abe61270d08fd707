// sincos_near (util/sincos_near.hpp) against glibc: the angle-sum series agrees with glibc's sin and
// cos to <= 2 ulp wherever it is used (|x - x0| <= min(2^-6, min(|sin x0|, |cos x0|) / 16); 2 million
// random pairs, half over |x0| <= 64 and half over |x0| <= pi/4, and 1 million near the zeros of sin
// and cos), and sincos_of's result exactly elsewhere. The anchors' sin and cos are sincos_of's:
// sincos_small.hpp's polynomials for |x0| <= pi/4, glibc's beyond.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <limits>
#include <random>

#include "teleop/util/sincos_near.hpp"
#include "unit_shared.hpp"

namespace {
using teleop::SinCos;

using teleop::test::ulps;

struct Tally {
  double max_ulp = 0.0;
  long series = 0, total = 0;
  void check(double x0, double x) {
    const teleop::SinCosAnchor a = teleop::sincos_anchor(x0);
    SinCos ref;
    ::sincos(x, &ref.s, &ref.c);  // glibc
    SinCos r{};
    ++total;
    if (teleop::sincos_series(a, x, r)) {
      ++series;
      max_ulp = std::max({max_ulp, ulps(r.s, ref.s), ulps(r.c, ref.c)});
    }
    const SinCos n = teleop::sincos_near(a, x);
    if (!teleop::sincos_series(a, x, r)) {  // the fallback is sincos_of's, bit for bit
      const SinCos f = teleop::sincos_of(x);
      EXPECT_EQ(n.s, f.s);
      EXPECT_EQ(n.c, f.c);
    }
  }
};

// Offsets as RK4 makes them: x = x0 + c h k rounded, |c h k| log-uniform in [2^-40, 2^-6], either sign.
double offset(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> e(-40.0, -6.0);
  const double d = std::exp2(e(rng));
  return (rng() & 1) ? d : -d;
}
}  // namespace

TEST(SinCosNear, SeriesWithinTwoUlpOfGlibc) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> x0s(-64.0, 64.0), small(-M_PI / 4, M_PI / 4);
  Tally t;
  for (int i = 0; i < 2000000; ++i) {
    const double x0 = (i & 1) ? x0s(rng) : small(rng);
    t.check(x0, x0 + offset(rng));
  }
  std::printf("uniform x0 (|x0| <= 64, <= pi/4): max %.3f ulp, series on %ld of %ld\n", t.max_ulp, t.series, t.total);
  EXPECT_LE(t.max_ulp, 2.0);
  EXPECT_GT(t.series, t.total * 98 / 100);  // the fallback is rare away from the zeros
}

TEST(SinCosNear, NearTheZerosOfSinAndCos) {
  // x0 within 2^-4 of k pi / 2, |k| <= 40, and the small angles the two-link plants run at (|q| ~ 0.01).
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> k(-40, 40);
  std::uniform_real_distribution<double> near(-0.0625, 0.0625);
  Tally t;
  for (int i = 0; i < 1000000; ++i) {
    const double x0 = k(rng) * (M_PI / 2) + near(rng);
    t.check(x0, x0 + offset(rng));
  }
  std::printf("near zeros: max %.3f ulp, series on %ld of %ld\n", t.max_ulp, t.series, t.total);
  EXPECT_LE(t.max_ulp, 2.0);
  EXPECT_GT(t.series, 0);
  EXPECT_LT(t.series, t.total);  // the cancellation guard was taken too
}

TEST(SinCosNear, GlibcAboveTheBoundAndForNonFinite) {
  const double x0 = 0.7;  // min(|sin|, |cos|) / 16 > 2^-6: the bound is 2^-6
  const teleop::SinCosAnchor a = teleop::sincos_anchor(x0);
  EXPECT_EQ(a.bound, teleop::kSinCosNearBound);
  SinCos r{};
  const double up = x0 + 0.015625;  // exactly representable: x - x0 = 2^-6
  EXPECT_TRUE(teleop::sincos_series(a, up, r));
  EXPECT_FALSE(teleop::sincos_series(a, std::nextafter(up, 1.0), r));
  for (double x : {x0 + 0.02, x0 - 1.0, 100.0}) {
    const SinCos n = teleop::sincos_near(a, x), ref = teleop::sincos_of(x);
    EXPECT_EQ(n.s, ref.s);
    EXPECT_EQ(n.c, ref.c);
  }
  // Near a zero of sin: the bound shrinks to |sin x0| / 16.
  const teleop::SinCosAnchor z = teleop::sincos_anchor(1e-3);
  EXPECT_EQ(z.bound, std::sin(1e-3) / 16);
  EXPECT_FALSE(teleop::sincos_series(z, 1e-3 + 1e-4, r));
  EXPECT_TRUE(teleop::sincos_series(z, 1e-3 + 5e-5, r));
  const SinCos nan = teleop::sincos_near(a, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isnan(nan.s) && std::isnan(nan.c));
  const SinCos inf = teleop::sincos_near(a, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(inf.s) && std::isnan(inf.c));
  const SinCos same = teleop::sincos_near(teleop::sincos_anchor(0.0), 0.0);  // d = 0: the anchor's values
  EXPECT_EQ(same.s, 0.0);
  EXPECT_EQ(same.c, 1.0);
}

TEST(SinCosNear, SineNearAlongAPhaseRamp) {
  // sin(w t + phi) at the RK4 time points of 60 s at 1 kHz (t, t + dt/2, t + dt), the inputs' use:
  // every value within 2 ulp of glibc's (one angle-sum step from an anchor, nothing accumulates).
  for (const double w : {0.1 * M_PI, 0.2 * M_PI, 4.0 * M_PI / 3.0, 100.0}) {
    teleop::SineNear sine;
    double worst = 0.0;
    for (int k = 0; k < 60000; ++k) {
      for (const double t : {k * 1e-3, k * 1e-3 + 5e-4, (k + 1) * 1e-3}) {
        const double x = w * t + 0.3;
        worst = std::max(worst, ulps(sine(x), std::sin(x)));
      }
    }
    std::printf("SineNear, w = %g rad/s: max %.3f ulp over 60 s\n", w, worst);
    EXPECT_LE(worst, 2.0) << w;
  }
}

// Bits of a double (EXPECT_EQ on doubles would take -0.0 == 0.0 and fail NaN == NaN).
static std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(SinCosNear, PairIsTheScalarOneBitForBit) {
  // sincos_near2 (both angles' series in one SSE2 register) against sincos_near of each angle: the
  // same bits, in the series, at x = x0, beyond the bound, near the zeros of sin, at -0.0 and NaN.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x0d(-3.0, 3.0), small(-0.02, 0.02), tiny(-1e-4, 1e-4);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  long both_series = 0;
  auto check = [&](double a0, double xa, double b0, double xb) {
    const teleop::SinCosAnchor a = teleop::sincos_anchor(a0), b = teleop::sincos_anchor(b0);
    SinCos ra{}, rb{}, t{};
    teleop::sincos_near2(a, b, xa, xb, ra, rb);
    const SinCos sa = teleop::sincos_near(a, xa), sb = teleop::sincos_near(b, xb);
    EXPECT_EQ(bits(ra.s), bits(sa.s)) << a0 << " " << xa;
    EXPECT_EQ(bits(ra.c), bits(sa.c)) << a0 << " " << xa;
    EXPECT_EQ(bits(rb.s), bits(sb.s)) << b0 << " " << xb;
    EXPECT_EQ(bits(rb.c), bits(sb.c)) << b0 << " " << xb;
    both_series += teleop::sincos_series(a, xa, t) && teleop::sincos_series(b, xb, t);
  };
  for (int i = 0; i < 1000000; ++i) {
    const double a0 = x0d(rng), b0 = x0d(rng);
    auto& d = (i % 2) ? tiny : small;
    check(a0, a0 + d(rng), b0, b0 + d(rng));
    if (i % 10 == 0) check(a0, a0, b0, b0 + d(rng));  // one lane at its anchor
  }
  EXPECT_GT(both_series, 500000);  // the paired series ran
  for (const double z : {0.0, -0.0, 1e-300, -1e-300}) {
    check(z, z, 0.3, 0.3 + 1e-4);
    check(0.3, 0.3 + 1e-4, z, z);
    check(z, z, z, z);
  }
  check(0.3, nan, 0.2, 0.2 + 1e-4);
  check(0.3, 0.3 + 1e-4, nan, nan);
  check(nan, 0.1, 0.2, 0.2);
  check(0.3, std::numeric_limits<double>::infinity(), 0.2, 0.2 + 1e-4);
}

TEST(SinCosNear, AnchorsInLanesAreTheScalarOnesBitForBit) {
  // sincos_anchor_lanes (the simulator's paired plants: both arms' anchors at once) against
  // sincos_anchor of each lane: the same x0, sin, cos and bound bits, with both angles inside pi/4
  // (the polynomials in lanes), one or both beyond (glibc per lane), at +-0, +-pi/4 and NaN.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> inside(-0.78, 0.78), wide(-4.0, 4.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto check = [](double x, double y) {
    const teleop::SinCosAnchorLanes l = teleop::sincos_anchor_lanes(teleop::Lanes(x, y));
    for (int i = 0; i < 2; ++i) {
      const teleop::SinCosAnchor got = l.lane(i), want = teleop::sincos_anchor(i == 0 ? x : y);
      ASSERT_EQ(bits(got.x0), bits(want.x0)) << x << " " << y << " lane " << i;
      ASSERT_EQ(bits(got.at.s), bits(want.at.s)) << x << " " << y << " lane " << i;
      ASSERT_EQ(bits(got.at.c), bits(want.at.c)) << x << " " << y << " lane " << i;
      ASSERT_EQ(bits(got.bound), bits(want.bound)) << x << " " << y << " lane " << i;
    }
  };
  for (int i = 0; i < 200000; ++i) {
    check(inside(rng), inside(rng));
    check(wide(rng), inside(rng));
    check(inside(rng), wide(rng));
  }
  const double edge = teleop::kSinCosSmallMax;
  for (const double z : {0.0, -0.0, 1e-300, edge, -edge, std::nextafter(edge, 1.0), 1.5707963267948966, nan}) {
    check(z, 0.3);
    check(0.3, z);
    check(z, z);
  }
}
