#pragma once
// Private helper: a uniform draw in [lo, hi] from mt19937_64 with a fixed, portable recipe
// (std::uniform_real_distribution is not specified bit-for-bit across standard libraries).
#include <algorithm>
#include <cstdint>
#include <random>

namespace teleop::detail {

/// u in [0, 1) from the top 53 bits of one 64-bit draw.
inline double unit_draw(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Uniform value in [lo, hi] (lo <= hi), clamped so rounding never leaves the interval.
inline double uniform_draw(std::mt19937_64& rng, double lo, double hi) {
  return std::min(hi, lo + (hi - lo) * unit_draw(rng));
}

}  // namespace teleop::detail
