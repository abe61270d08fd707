#include "teleop/io/format_g9.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "teleop/io/eight_digits.hpp"

namespace teleop {

namespace {
constexpr int kDigits = 9;  // %.9g
constexpr int kMinFastE = -14, kMaxFastE = 8;  // 10^(8-E) exact in a double for these E
// 10^k, k = 0..22: exact in a double.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
// The double nearest 10^k, k = -15..9 (kTen[k + 15]); 1e-k is 1.0 / 1e k, a correctly rounded quotient.
constexpr double kTen[] = {1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3,
                           1e-2,  1e-1,  1e0,   1e1,   1e2,   1e3,   1e4,   1e5,  1e6,  1e7,  1e8,  1e9};
double ten(int k) { return kTen[k + 15]; }
// "00" .. "99" (the exponent of style e).
constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "eight_digits' word is stored byte by byte");

char* exact(char* out, double v) { return std::to_chars(out, out + 24, v, std::chars_format::general, kDigits).ptr; }

// The 9 decimal digits of d (1e8 <= d < 1e9) at b[0..8]; returns how many remain without trailing zeros.
int nine_digits(std::uint32_t d, char* b) {
  const std::uint32_t first = d / 100000000u;
  const std::uint64_t rest = io_detail::eight_digits(d - first * 100000000u);
  b[0] = static_cast<char>('0' + first);
  const std::uint64_t chars = rest + 0x3030303030303030ull;  // '0' added to each digit byte
  std::memcpy(b + 1, &chars, 8);
  return kDigits - io_detail::trailing_zero_digits(rest);  // %g drops trailing zeros
}
}  // namespace

char* format_g9(char* out, double v) {
  const double a = std::fabs(v);
  if (!(a >= ten(kMinFastE) && a < 1e9)) return exact(out, v);  // zero, inf, tiny and huge: to_chars
  // E = floor(log10 a): from the binary exponent (log10 2 ~ 78913 / 2^18), then the table.
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  const int be = static_cast<int>(bits >> 52) - 1023;
  int e = (be * 78913) >> 18;  // floor(be log10 2): E or E - 1
  if (a >= ten(e + 1)) ++e;
  if (a < ten(e)) --e;
  if (e < kMinFastE || e > kMaxFastE) return exact(out, v);
  const double scaled = a * kPow10[8 - e];  // in [1e8, 1e9): one rounding (10^(8-E) is exact)
  if (scaled < 1e8 || scaled >= 1e9) return exact(out, v);  // a misjudged E
  const std::uint32_t whole = static_cast<std::uint32_t>(scaled);  // floor: scaled is positive
  const double frac = scaled - whole;
  if (std::fabs(frac - 0.5) <= 1e-6) return exact(out, v);  // within 1e-6 of a midpoint
  std::uint32_t d = whole + (frac > 0.5 ? 1 : 0);
  if (d == 1000000000u) {  // rounded up to the next power of ten
    d = 100000000u;
    ++e;
  }
  if (e > kMaxFastE) return exact(out, v);  // 1e+09: style e with a positive exponent
  char b[16];
  const int n = nine_digits(d, b);
  if (v < 0) *out++ = '-';
  if (e >= 0) {  // style f with 8 - E decimals: b[0..E], then '.' and the rest when there is one
    std::memcpy(out, b, 9);
    if (n <= e + 1) return out + e + 1;
    out[e + 1] = '.';
    std::memcpy(out + e + 2, b + e + 1, 8);
    return out + n + 1;
  }
  if (e >= -4) {  // style f: "0.", -E - 1 zeros, the n digits
    std::memcpy(out, "0.000", 5);
    std::memcpy(out + 1 - e, b, 9);
    return out + 1 - e + n;
  }
  // style e (E in [-14, -5]): d[.ddd]e-XX
  out[0] = b[0];
  char* p = out + 1;
  if (n > 1) {
    *p = '.';
    std::memcpy(p + 1, b + 1, 8);
    p += n;
  }
  std::memcpy(p, "e-", 2);
  std::memcpy(p + 2, kPairs + 2 * (-e), 2);
  return p + 4;
}

}  // namespace teleop
