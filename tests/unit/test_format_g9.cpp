// format_g9 (io/format_g9.hpp) against the C library's printf("%.9g"): the telemetry CSV's text
// must not change with the faster formatting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "teleop/io/format_g9.hpp"

namespace {

std::string g9(double v) {
  char buf[32];
  return std::string(buf, teleop::format_g9(buf, v));
}
std::string printf_g9(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

TEST(FormatG9, MatchesPrintfOnRandomMagnitudesTiesAndRoundedDecimals) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> exponent(-16.0, 11.0), sign(-1.0, 1.0);
  for (int i = 0; i < 300000; ++i) {
    double v = std::copysign(std::pow(10.0, exponent(rng)), sign(rng));
    if (i % 3 == 1) v = std::ldexp(std::round(std::ldexp(v, 30 - std::ilogb(v))), std::ilogb(v) - 30);  // exact ties
    if (i % 3 == 2) v = std::round(v * 1e9) / 1e9;  // short decimals
    ASSERT_EQ(g9(v), printf_g9(v)) << "v = " << std::hexfloat << v;
  }
}

TEST(FormatG9, MatchesPrintfAcrossEveryBinaryExponent) {
  for (int k = -1074; k < 1024; ++k)
    for (double m : {1.0, 1.25, 1.0000000005, 1.999999999, 1.9999999999})
      for (double s : {1.0, -1.0}) {
        const double v = s * std::ldexp(m, k);
        ASSERT_EQ(g9(v), printf_g9(v)) << "v = " << std::hexfloat << v;
      }
}

TEST(FormatG9, SpecialValuesAndRoundingCarries) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {0.0, -0.0, inf, -inf, 5e-324, 1e-4, 9.9999999995e-5, 999999999.4, 999999999.5, 99999.99995,
                   0.1, 123456789.0, 1234567890.0, 1.0 / 3.0})
    EXPECT_EQ(g9(v), printf_g9(v)) << "v = " << std::hexfloat << v;
}

}  // namespace
