#pragma once
// Leaving safe mode without a jump (issue 6 §2; dVRK's alignment is the model): the slave's
// reference-filter input moves linearly from the held position to the live received position
// over ramp_s, r(t) = q_hold + alpha(t) (q_live(t) - q_hold), alpha = (t - t0) / ramp_s in [0, 1].
// Linear, because its rate is constant and known: the step between ticks is at most
// |q_live - q_hold| dt / ramp_s plus the live motion itself, and H_r (§3.4.1) smooths the corners.
#include "teleop/control/time_ramp.hpp"
#include "teleop/types.hpp"

namespace teleop {

class ReferenceRamp {
 public:
  using JVec = JointVec;

  /// ramp_s >= 0 (s); 0 means the live position is taken at once.
  explicit ReferenceRamp(double ramp_s) : ramp_(ramp_s) {}

  /// Starts a ramp at t0 from q_hold.
  void start(double t0, const JVec& q_hold) {
    ramp_.start(t0);
    from_ = q_hold;
  }
  void stop() { ramp_.stop(); }

  /// The filter input at t for the live position; ends the ramp once alpha reaches 1.
  JVec blend(double t, const JVec& q_live) {
    if (!ramp_.active()) return q_live;
    const double alpha = ramp_.advance(t);
    if (alpha >= 1.0) return q_live;
    return from_ + alpha * (q_live - from_);
  }

  bool active() const { return ramp_.active(); }
  double ramp_s() const { return ramp_.ramp_s(); }

 private:
  TimeRamp ramp_;
  JVec from_;
};

}  // namespace teleop
