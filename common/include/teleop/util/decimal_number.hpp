#pragma once
// The one rule for a number written as text in an input (the config's YAML numbers, the CSV
// readers' fields): the whole text is a finite decimal number, as strtod reads it, without what
// strtod reads beyond YAML's float syntax: hexadecimal (0x1p3, -0X10), inf / nan / infinity in
// any case (and YAML's .inf, .nan), leading whitespace (strtod skips it; a YAML scalar or a
// trimmed field has none left, so there it is a character strtod would have hidden). A leading
// '+' stays allowed (YAML's float syntax has it). Pure.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>

namespace teleop {

/// What a text is as a number (parse_decimal).
enum class NumberText {
  kOk,
  kNotANumber,   ///< empty, not read whole by strtod, or led by whitespace
  kNonFinite,    ///< inf, nan, infinity (any case, signed), .inf, .nan, or a decimal beyond DBL_MAX
  kHexadecimal,  ///< strtod reads it, a decimal syntax does not
};

namespace decimal_detail {

/// inf, nan or infinity once signs and dots are dropped (.inf, -.Inf, NaN: YAML's spellings too).
inline bool looks_non_finite(const std::string& s) {
  std::string t;
  for (char ch : s)
    if (ch != '+' && ch != '-' && ch != '.') t += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return t == "inf" || t == "nan" || t == "infinity";
}

/// 0x or 0X after an optional sign.
inline bool is_hex_number(const std::string& s) {
  const std::size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  return s.size() >= i + 2 && s[i] == '0' && (s[i + 1] == 'x' || s[i + 1] == 'X');
}

}  // namespace decimal_detail

/// Reads `s` into `out` (set only for kOk). The verdicts in this order: text led by whitespace
/// (not a number), a non-finite value (also one strtod does not read whole but that spells one,
/// ".inf"), text not read whole, a hexadecimal number.
inline NumberText parse_decimal(const std::string& s, double& out) {
  if (!s.empty() && std::isspace(static_cast<unsigned char>(s[0]))) return NumberText::kNotANumber;
  char* end = nullptr;
  const double v = s.empty() ? 0.0 : std::strtod(s.c_str(), &end);
  const bool parsed = !s.empty() && end == s.c_str() + s.size();
  if ((parsed && !std::isfinite(v)) || (!parsed && decimal_detail::looks_non_finite(s))) return NumberText::kNonFinite;
  if (!parsed) return NumberText::kNotANumber;
  if (decimal_detail::is_hex_number(s)) return NumberText::kHexadecimal;
  out = v;
  return NumberText::kOk;
}

/// `s` with every byte outside printable ASCII as \xNN, for a message that quotes an input's text.
inline std::string visible_text(const std::string& s) {
  static const char* const kHex = "0123456789abcdef";
  std::string r;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      r += ch;
    } else {
      r += "\\x";
      r += kHex[c >> 4];
      r += kHex[c & 0xf];
    }
  }
  return r;
}

}  // namespace teleop
