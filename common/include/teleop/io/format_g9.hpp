#pragma once
// Telemetry numbers: exactly the characters of printf("%.9g", v), the CSV's format, about ten
// times faster than printf for the usual magnitudes.
namespace teleop {

/// Writes %.9g of a non-NaN v at out (at most 16 characters, no terminator); returns the end.
/// The buffer must hold 24 bytes from out: the bytes after the end may be overwritten.
/// 1e-14 <= |v| < 1e9: the 9 digits from one exact-power-of-ten scaling (its error, at most
/// 1.2e-7 of the 9th digit, cannot move a rounding unless the scaled value lies within 1e-6 of a
/// midpoint), the last eight generated in one word (io/eight_digits.hpp); those near-midpoint
/// values, and every other magnitude, go to std::to_chars(general, 9), which C++17 defines as
/// printf's %.9g.
char* format_g9(char* out, double v);

}  // namespace teleop
