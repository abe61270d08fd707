#pragma once
// The eight decimal digits of a number below 1e8 in one 64-bit word, without a division loop
// (format_g9's digit generation): lane arithmetic, each step exact for its lanes' ranges.
#include <cstdint>

namespace teleop::io_detail {

/// Digit values (0..9, not characters) of x < 1e8 in bytes 0..7, the most significant digit in
/// byte 0 (first in memory on a little-endian machine).
inline std::uint64_t eight_digits(std::uint32_t x) {
  // two 32-bit lanes: x / 10^4 (digits 1-4) and x % 10^4 (digits 5-8)
  const std::uint64_t quads = (x / 10000u) | (static_cast<std::uint64_t>(x % 10000u) << 32);
  // each lane (< 10^4) into two 16-bit lanes, / 100 and % 100: floor(y * 10486 / 2^20) = y / 100 for y < 10^4
  const std::uint64_t hi_pairs = ((quads * 10486u) >> 20) & 0x0000007F0000007Full;
  const std::uint64_t pairs = ((quads - 100u * hi_pairs) << 16) | hi_pairs;
  // each 16-bit lane (< 100) into two bytes, / 10 and % 10: floor(y * 103 / 2^10) = y / 10 for y < 100
  const std::uint64_t tens = ((pairs * 103u) >> 10) & 0x000F000F000F000Full;
  return tens | ((pairs - 10u * tens) << 8);
}

/// How many of the eight digits of eight_digits(x) end in zeros (8 for x = 0).
inline int trailing_zero_digits(std::uint64_t digits) {
  return digits == 0 ? 8 : __builtin_clzll(digits) / 8;
}

}  // namespace teleop::io_detail
