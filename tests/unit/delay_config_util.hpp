#pragma once
// Helper of the delay-line tests: a delay process config of `kind` with bounds [lo, hi] (the
// constant's value hi), a hold time for piecewise and max_rate 0.5 for smooth.
#include "teleop/delay/delay_process.hpp"

namespace teleop::test {

inline DelayProcessConfig delay_config(DelayProcessConfig::Kind kind, double lo, double hi, double hold_s) {
  DelayProcessConfig c;
  c.kind = kind;
  c.value_s = hi;
  c.min_s = lo;
  c.max_s = hi;
  c.hold_s = hold_s;
  c.max_rate = 0.5;
  return c;
}

}  // namespace teleop::test
