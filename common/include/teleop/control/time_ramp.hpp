#pragma once
// A linear ramp in time: alpha(t) = (t - t0) / ramp_s, clamped to [0, 1], ending once it reaches 1.
// The slave's ReferenceRamp (out of a hold) and ReferenceStepFade (a step of the received
// reference) blend with it; the master side counts its ramps in periods instead (step_ramp.hpp).
#include <algorithm>

namespace teleop {

class TimeRamp {
 public:
  /// ramp_s >= 0 (s); 0 means a ramp never runs (start() leaves it inactive).
  explicit TimeRamp(double ramp_s) : ramp_s_(ramp_s) {}

  void start(double t0) {
    t0_ = t0;
    active_ = ramp_s_ > 0.0;
  }
  void stop() { active_ = false; }

  /// alpha at t; 1 (and the ramp ends) once (t - t0) reaches ramp_s. Only while active().
  double advance(double t) {
    const double alpha = std::clamp((t - t0_) / ramp_s_, 0.0, 1.0);
    if (alpha >= 1.0) active_ = false;
    return alpha;
  }

  bool active() const { return active_; }
  double ramp_s() const { return ramp_s_; }

 private:
  double ramp_s_;
  double t0_ = 0.0;
  bool active_ = false;
};

}  // namespace teleop
