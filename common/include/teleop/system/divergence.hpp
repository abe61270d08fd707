#pragma once
// The simulator's divergence rule (closed_loop_sim.cpp): a non-finite value or |value| above
// run.divergence_bound. The message has the simulator's format.
#include <cmath>
#include <sstream>
#include <string>

namespace teleop {

/// If some entry of `v` is bad, sets `message` (when still empty) and returns true.
template <class V>
bool diverged_entry(const char* name, const V& v, double t, double bound, std::string& message) {
  for (int i = 0; i < static_cast<int>(v.size()); ++i) {
    const double x = v(i);
    if (!std::isfinite(x) || std::fabs(x) > bound) {
      if (message.empty()) {
        std::ostringstream os;
        os << name << "[" << i + 1 << "] = " << x << " at t = " << t << " s (bound " << bound << ")";
        message = os.str();
      }
      return true;
    }
  }
  return false;
}

}  // namespace teleop
