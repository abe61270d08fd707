#pragma once
// Where a latched fault holds the arm (issue 6 §1): the last position whose arm state passed every
// check (finite, within run.divergence_bound and the joint limits, fresh), never the reading that
// latched the fault. A sensor glitch reporting q = 1e6 rad must not become the hold's target: K_p
// (q_hold - q) towards it is a full-torque command. Fixed at the first fault tick; if no state had
// passed by then, at the first one that passes afterwards (until then there is none: zero torque).
// The last passing position comes from the loop core's PublishedArmState (one copy a tick, shared).
#include "teleop/types.hpp"

namespace teleop {

class FaultHoldAnchor {
 public:
  using JVec = JointVec;

  /// At every fault tick, with the last position that passed every check (null while none has): the
  /// hold's position, fixed from the first call that has one, or null while there is none.
  const JVec* hold(const JVec* last_passed) {
    if (!fixed_ && last_passed) {
      q_ = *last_passed;  // once, at the fault
      fixed_ = true;
    }
    return fixed_ ? &q_ : nullptr;
  }

 private:
  JVec q_;
  bool fixed_ = false;
};

}  // namespace teleop
