#pragma once
// Taking a step of the received reference without a step in the slave's reference-filter input:
// when the sample taken into use is not continuous with the one before it (it follows refused
// samples, or its t_exp is more than safety.reference_gap_s newer than any before it), the
// offset between the input used last and the new sample is faded out over ramp_s while the live
// reference keeps its own motion (bumpless transfer):
//   r(t) = x(t) + (1 - alpha(t)) d0,  d0 = r_prev - x(t0),  alpha = (t - t0) / ramp_s in [0, 1],
// x being what the input would be without the fade (the received q_m, or ReferenceRamp's blend
// after a hold). r(t0) = r_prev, so nothing steps; the fade adds at most |d0| dt / ramp_s a period
// to x's own motion (H_r, §3.4.1, then smooths its corners). Unlike ReferenceRamp, which starts
// from a fixed position after a hold, a small step costs a small offset, not a lag behind a moving
// master for ramp_s.
#include "teleop/control/time_ramp.hpp"
#include "teleop/types.hpp"

namespace teleop {

class ReferenceStepFade {
 public:
  using JVec = JointVec;

  /// ramp_s >= 0 (s); 0 means the new reference is taken at once.
  explicit ReferenceStepFade(double ramp_s) : ramp_(ramp_s) {}

  /// Starts a fade at t0: the input used last was r_prev, the new one would be x0.
  void start(double t0, const JVec& r_prev, const JVec& x0) {
    ramp_.start(t0);
    d0_ = r_prev - x0;
  }
  void stop() { ramp_.stop(); }

  /// The filter input at t for the input x without the fade; ends the fade once alpha reaches 1.
  JVec apply(double t, const JVec& x) {
    if (!ramp_.active()) return x;
    const double alpha = ramp_.advance(t);
    if (alpha >= 1.0) return x;
    return x + (1.0 - alpha) * d0_;
  }

  bool active() const { return ramp_.active(); }
  /// The offset at the start, r_prev - x(t0).
  const JVec& offset() const { return d0_; }

 private:
  TimeRamp ramp_;
  JVec d0_;
};

}  // namespace teleop
