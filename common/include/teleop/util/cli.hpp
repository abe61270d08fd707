#pragma once
// Command lines of every program, over CLI11 (header-only; include it only in a main):
// parse errors print `<program>: usage error: <what>` and a pointer to --help and give
// kExitUsage, --help prints on stdout and gives kExitOk; validators refuse non-finite,
// out-of-range and malformed numbers with a message naming the option and its real bounds.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "teleop/exit_codes.hpp"
#include "teleop/util/format_number.hpp"

namespace teleop::cli {

/// `<program>: usage error: <what>` and the --help pointer, on stderr.
inline void print_usage_error(const std::string& program, const std::string& what) {
  std::fprintf(stderr, "%s: usage error: %s\n%s: see '%s --help'\n", program.c_str(), what.c_str(),
               program.c_str(), program.c_str());
}

/// Parses the command line. Returns -1 to go on, else the exit code: kExitOk after --help
/// (printed on stdout), kExitUsage after a parse error (printed as above).
inline int parse(CLI::App& app, const std::string& program, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    app.exit(e);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    print_usage_error(program, e.what());
    return kExitUsage;
  }
  return -1;
}

/// A finite decimal number in [lo, hi], or (lo, hi] when `lo_open`. Refuses nan, inf, hex
/// and trailing text. CLI11 prefixes the option name to the message.
inline CLI::Validator number_in(double lo, double hi, bool lo_open = false) {
  const std::string range = (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + "]";
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        const std::string want = "must be a finite number in " + range + " (got '" + s + "')";
        if (s.empty() || s.find_first_of("xXpP") != std::string::npos) return want;
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end != s.c_str() + s.size() || !std::isfinite(v)) return want;
        if (v > hi || v < lo || (lo_open && v == lo)) return want;
        return "";
      },
      "NUMBER in " + range);
}

/// A decimal integer in [lo, hi] (no sign for lo >= 0), rewritten without leading zeros (CLI11
/// would read "010" as octal). Use with ->transform().
inline CLI::Validator integer_in(std::int64_t lo, std::int64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        const std::string want = "must be a decimal integer in " + range + " (got '" + s + "')";
        std::size_t i = (!s.empty() && s[0] == '-') ? 1 : 0;
        if (i == s.size()) return want;
        for (std::size_t k = i; k < s.size(); ++k)
          if (s[k] < '0' || s[k] > '9') return want;
        errno = 0;
        const long long v = std::strtoll(s.c_str(), nullptr, 10);
        if (errno == ERANGE || v < lo || v > hi) return want;
        s = std::to_string(v);
        return "";
      },
      "INT in " + range);
}

/// A decimal integer in [0, 2^64 - 1] (the full uint64 range, e.g. a seed), rewritten without
/// leading zeros. Use with ->transform().
inline CLI::Validator unsigned64() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const std::string want = "must be a decimal integer in [0, 18446744073709551615] (got '" + s + "')";
        if (s.empty()) return want;
        for (char ch : s)
          if (ch < '0' || ch > '9') return want;
        errno = 0;
        const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
        if (errno == ERANGE) return want;
        s = std::to_string(v);
        return "";
      },
      "UINT64");
}

}  // namespace teleop::cli
