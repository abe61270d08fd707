#include "teleop/io/format_g9.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>

namespace teleop {

namespace {
constexpr int kDigits = 9;  // %.9g
// 10^k, k = 0..13: exact in a double.
constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13};

char* exact(char* out, double v) { return std::to_chars(out, out + 24, v, std::chars_format::general, kDigits).ptr; }
}  // namespace

char* format_g9(char* out, double v) {
  const double a = std::fabs(v);
  if (!(a >= 1e-4 && a < 1e9)) return exact(out, v);  // %g's style e, zero, inf, subnormals
  // E = floor(log10 a), from the table (1e-4 <= a < 1e9: E in [-4, 8]).
  int e = 8;
  while (e > -4 && a < (e >= 0 ? kPow10[e] : 1.0 / kPow10[-e])) --e;
  const double scaled = a * kPow10[8 - e];  // in [1e8, 1e9): one rounding (10^(8-E) is exact)
  const double whole = std::floor(scaled), frac = scaled - whole;
  // A misjudged E (1/10^k is not exact) shows as scaled outside [1e8, 1e9).
  if (std::fabs(frac - 0.5) <= 1e-6 || scaled < 1e8 || scaled >= 1e9) return exact(out, v);
  std::uint64_t d = static_cast<std::uint64_t>(whole) + (frac > 0.5 ? 1 : 0);
  if (d == 1000000000u) {  // rounded up to the next power of ten
    if (e == 8) return exact(out, v);  // 1e+09: style e
    d = 100000000u;
    ++e;
  }
  char digits[kDigits];
  for (int i = kDigits - 1; i >= 0; --i, d /= 10) digits[i] = static_cast<char>('0' + d % 10);
  int n = kDigits;
  while (n > 1 && digits[n - 1] == '0') --n;  // %g drops trailing zeros
  if (v < 0) *out++ = '-';
  if (e >= 0) {  // style f with 8 - E decimals
    for (int i = 0; i <= e; ++i) *out++ = digits[i];
    if (n > e + 1) {
      *out++ = '.';
      for (int i = e + 1; i < n; ++i) *out++ = digits[i];
    }
  } else {
    *out++ = '0';
    *out++ = '.';
    for (int i = 0; i < -e - 1; ++i) *out++ = '0';
    for (int i = 0; i < n; ++i) *out++ = digits[i];
  }
  return out;
}

}  // namespace teleop
