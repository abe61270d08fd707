// format_g9 (io/format_g9.hpp) against the C library's printf("%.9g"): the telemetry CSV's text
// must not change with the faster formatting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "teleop/io/eight_digits.hpp"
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

namespace {

// 1e7 doubles against snprintf, in classes that each hit one part of format_g9 or of %g's rules.
TEST(FormatG9, MatchesPrintfOnTenMillionDoublesOfEveryClass) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(1.0, 10.0);
  const double inf = std::numeric_limits<double>::infinity();
  long checked = 0;
  auto check = [&](double v) {
    ASSERT_EQ(g9(v), printf_g9(v)) << "v = " << std::hexfloat << v;
    ++checked;
  };
  for (int i = 0; i < 2000000; ++i) {  // random bits: every exponent, subnormals, inf (NaN is the caller's)
    std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isnan(v)) check(v);
  }
  for (int k = -20; k <= 12; ++k)  // random in each decade, both signs
    for (int i = 0; i < 120000; ++i) check((i % 2 ? -1.0 : 1.0) * unit(rng) * std::pow(10.0, k));
  for (int i = 0; i < 2000000; ++i) {  // halfway cases: 9 digits and a 5 (decimal ties, and doubles next to them)
    const int k = static_cast<int>(rng() % 24) - 14;
    const double tie = (static_cast<double>(100000000 + rng() % 900000000) + 0.5) * std::pow(10.0, k - 8);
    const double v = i % 3 == 0 ? tie : std::nextafter(tie, i % 3 == 1 ? inf : -inf);
    check(i % 2 ? -v : v);
  }
  for (int i = 0; i < 1000000; ++i) {  // integers, around 2^53 too
    const std::uint64_t m = rng();
    check(static_cast<double>(m >> (rng() % 64)));
  }
  for (int k = -323; k <= 308; ++k) {  // powers of ten and their neighbours
    const double p = std::pow(10.0, k);
    for (double v : {p, std::nextafter(p, inf), std::nextafter(p, -inf), -p}) check(v);
  }
  for (double b : {1e-5, 1e-4, 1e8, 1e9, 1e-14, 1e-15}) {  // %g's exponent switch and format_g9's own range
    double up = b, down = b;
    for (int i = 0; i < 100000; ++i) {
      check(up);
      check(down);
      up = std::nextafter(up, inf);
      down = std::nextafter(down, 0.0);
    }
    for (int i = 0; i < 100000; ++i) check(b * (1.0 + (static_cast<double>(i) - 50000.0) * 1e-10));  // 9-digit round-ups
  }
  for (int i = 0; i < 500000; ++i) {  // subnormals
    const std::uint64_t bits = rng() >> 12;
    double v;
    std::memcpy(&v, &bits, sizeof v);
    check(i % 2 ? -v : v);
  }
  for (double v : {0.0, -0.0, inf, -inf, std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min()})
    check(v);
  EXPECT_GE(checked, 10000000);
}

// eight_digits over its whole domain, against an odometer of decimal digits.
TEST(FormatG9, EightDigitsMatchesDecimalDigitsForEveryNumberBelow1e8) {
  unsigned char digits[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (std::uint32_t x = 0; x < 100000000u; ++x) {
    std::uint64_t expected = 0;
    for (int i = 0; i < 8; ++i) expected |= static_cast<std::uint64_t>(digits[i]) << (8 * i);
    const std::uint64_t got = teleop::io_detail::eight_digits(x);
    if (got != expected) FAIL() << "x = " << x << ": " << std::hex << got << " != " << expected;
    int zeros = 0;
    while (zeros < 8 && digits[7 - zeros] == 0) ++zeros;
    if (teleop::io_detail::trailing_zero_digits(got) != zeros) FAIL() << "x = " << x << ": trailing zeros";
    for (int i = 7; i >= 0 && ++digits[i] == 10; --i) digits[i] = 0;  // x + 1
  }
}

}  // namespace
