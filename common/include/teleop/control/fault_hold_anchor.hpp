#pragma once
// Where a latched fault holds the arm (issue 6 §1): the last position whose arm state passed every
// check (finite, within run.divergence_bound and the joint limits, fresh), never the reading that
// latched the fault. A sensor glitch reporting q = 1e6 rad must not become the hold's target: K_p
// (q_hold - q) towards it is a full-torque command. Fixed at the first fault tick; if no state had
// passed by then, at the first one that passes afterwards (until then there is none: zero torque).
#include <cstring>

#include "teleop/types.hpp"

namespace teleop {

class FaultHoldAnchor {
 public:
  using JVec = JointVec;
  explicit FaultHoldAnchor(int n) : q_(JVec::Zero(n)) {}

  /// Every tick, before the command: q and whether this tick's arm state passed every check (a
  /// passing state has the arm's n joints: the checks compare it with the n-sized limits).
  void observe(const JVec& q, bool passed) {
    if (passed & !fixed_ & (q.size() == q_.size())) {  // every tick: n doubles, no resize
      std::memcpy(q_.data(), q.data(), sizeof(double) * static_cast<std::size_t>(q_.size()));
      known_ = true;
    }
  }
  /// At every fault tick: the hold's position (fixed from the first call that has one), or null while
  /// no state has passed.
  const JVec* hold() {
    fixed_ = fixed_ || known_;
    return fixed_ ? &q_ : nullptr;
  }

 private:
  JVec q_;
  bool known_ = false, fixed_ = false;
};

}  // namespace teleop
