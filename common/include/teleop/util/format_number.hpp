#pragma once
// Numbers in messages and in written YAML: the shortest decimal text (from %.6g up) that parses
// back to exactly the same double, so what a message shows is what the program holds.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace teleop {

/// The first %.Pg, P = 6..17, that strtod reads back as v. A finite v starts at P = max(6, k), k the
/// digits of its shortest round-trip text (std::to_chars): no P < k can read back. std::to_chars(v,
/// general, P) is printf's %.Pg (C++17 [charconv.to.chars]).
inline std::string format_number(double v) {
  char buf[40];
  if (!std::isfinite(v)) {
    for (int precision = 6; precision <= 17; ++precision) {
      std::snprintf(buf, sizeof buf, "%.*g", precision, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
  }
  const char* const e = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific).ptr;
  int shortest = 0;  // digits before the exponent of the shortest scientific text
  for (const char* c = buf; c < e && *c != 'e'; ++c) shortest += *c >= '0' && *c <= '9';
  for (int precision = shortest > 6 ? shortest : 6;; ++precision) {
    *std::to_chars(buf, buf + sizeof buf - 1, v, std::chars_format::general, precision).ptr = '\0';
    if (precision == 17 || std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

/// "[a, b, c]" of format_number's texts: any vector with size() and operator[] (std::vector, Eigen).
template <class V>
std::string format_numbers(const V& v) {
  std::string s = "[";
  for (decltype(v.size()) i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
  return s + "]";
}

}  // namespace teleop
