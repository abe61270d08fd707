#pragma once
// Numbers in messages and in written YAML: the shortest decimal text (from %.6g up) that parses
// back to exactly the same double, so what a message shows is what the program holds.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace teleop {

inline std::string format_number(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace teleop
