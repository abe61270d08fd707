// format_number (util/format_number.hpp): the first %.Pg, P = 6..17, that strtod reads back, the
// text of config echoes and messages. Checked against that definition (snprintf and strtod, P from
// 6 up) over doubles of every kind, and for the property itself (it reads back, and P - 1 would not).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "teleop/util/format_number.hpp"

namespace {

std::string by_definition(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

TEST(FormatNumber, IsTheFirstPrintfPrecisionFromSixThatReadsBack) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> unit(1.0, 10.0);
  auto check = [](double v) { ASSERT_EQ(teleop::format_number(v), by_definition(v)) << std::hexfloat << v; };
  for (int i = 0; i < 300000; ++i) {  // random bits: every exponent, subnormals, inf, NaN
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    check(v);
  }
  for (int k = -12; k <= 12; ++k)  // config-like magnitudes: short decimals and computed values
    for (int i = 0; i < 4000; ++i) {
      const double x = unit(rng) * std::pow(10.0, k);
      check(x);
      check(-std::round(x * 1e4) / 1e4);
      check(1.0 / x);
    }
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (double v : {0.0, -0.0, 1.0, 0.1, 1e-3, 2.5e-4, 123456.0, 1234567.0, 0.30000000000000004, 1e300, 5e-324, inf,
                   -inf, nan, -nan})
    check(v);
}

TEST(FormatNumber, ReadsBackAndIsNoLongerThanNeeded) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = rng() >> (i % 3);  // positive exponents and subnormals as well
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v) || v == 0.0) continue;
    const std::string s = teleop::format_number(v);
    ASSERT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
    int digits = 0;  // significant: from the first nonzero digit to the exponent
    for (char c : s.substr(s.find_first_of("123456789"), s.find('e') - s.find_first_of("123456789")))
      digits += c >= '0' && c <= '9';
    if (digits > 6) {  // one digit fewer does not read back
      char shorter[400];
      std::snprintf(shorter, sizeof shorter, "%.*g", digits - 1, v);
      EXPECT_NE(std::strtod(shorter, nullptr), v) << s << " vs " << shorter;
    }
  }
}

}  // namespace
