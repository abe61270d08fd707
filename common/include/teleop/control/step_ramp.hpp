#pragma once
// A linear ramp counted in control periods: s_i = min(1, i / steps) at the i-th step after
// start(), steps = safety.ramp_s / dt. The master side uses two (MasterSideT): a --join's fade-in
// of the environment torque and the blend to a restarted slave's estimate. Counted in steps, not
// in time as the slave's ReferenceRamp is (reference_ramp.hpp: alpha = (t - t0) / ramp_s), because
// MasterSideT::step gets no time; the two agree to rounding at whole periods.
#include <cstdint>

namespace teleop {

class StepRamp {
 public:
  /// steps >= 0; 0 means a ramp never runs (start() leaves it inactive).
  explicit StepRamp(std::uint64_t steps) : steps_(steps) {}

  /// Starts a ramp: the next advance() is its first step.
  void start() {
    i_ = 0;
    active_ = steps_ > 0;
  }

  /// The next step's s = min(1, i / steps); the ramp ends with the step where s reaches 1.
  /// Only while active().
  double advance() {
    ++i_;
    if (i_ >= steps_) {
      active_ = false;
      return 1.0;
    }
    return static_cast<double>(i_) / static_cast<double>(steps_);
  }

  bool active() const { return active_; }

 private:
  std::uint64_t steps_;
  std::uint64_t i_ = 0;
  bool active_ = false;
};

}  // namespace teleop
