#pragma once
// Private helper: constructor parameter checks that throw std::invalid_argument naming the field.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace teleop::detail {

inline std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Throws unless `v` is finite and >= 0.
inline void require_finite_nonneg(const char* who, const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0)
    throw std::invalid_argument(std::string(who) + ": " + field + " must be finite and >= 0 (got " +
                                num(v) + ")");
}

/// Throws unless lo, hi are finite, >= 0 and lo <= hi.
inline void require_bounds(const char* who, double lo, double hi) {
  require_finite_nonneg(who, "min_s", lo);
  require_finite_nonneg(who, "max_s", hi);
  if (lo > hi)
    throw std::invalid_argument(std::string(who) + ": min_s (" + num(lo) + ") must be <= max_s (" +
                                num(hi) + ")");
}

/// Throws unless t (a send time) is finite.
inline void require_finite_time(const char* who, double t) {
  if (!std::isfinite(t))
    throw std::invalid_argument(std::string(who) + ": t_send must be finite (got " + num(t) + ")");
}

}  // namespace teleop::detail
