#pragma once
// What a side sends of its own arm (issue 6 §1): only arm states that passed every check. A
// reading that failed one (a sensor glitch of q = 1e6 rad, a joint past its limit, a stale or
// non-finite state) latches this side's fault and never reaches the other side: there it would be
// tracked, or refused with a fault of its own, so that one glitch stopped both arms. In its place
// the last state that passed is sent, at rest (qdot 0): the other side tracks an arm that holds, as
// the fault hold holds it (FaultHoldAnchor, anchored at last_passed_q()). Until a state has passed there is nothing to send.
#include "teleop/plant/arm_driver.hpp"

namespace teleop {

class PublishedArmState {
 public:
  explicit PublishedArmState(int n) : s_(n) {}

  /// Every tick, after the arm-state check: `passed`, this tick's state passed every check (a passing
  /// state has the arm's n joints).
  void observe(const ArmState& s, bool passed) {
    const auto n = s_.q.size();
    if (passed & (s.q.size() == n) & (s.qdot.size() == n)) {  // every tick: 2 n doubles, no resize
      n == 2 ? copy<2>(s) : copy<0>(s);
      known_ = true;
    } else {
      s_.qdot.setZero();
    }
  }
  /// A state has passed: there is something to send.
  bool known() const { return known_; }
  /// The position of the last state that passed, or null while none has (the fault hold's anchor).
  const JointVec* last_passed_q() const { return known_ ? &s_.q : nullptr; }
  /// The state to send (q and qdot; the other fields are ArmState(n)'s): this tick's if it passed,
  /// else the last that passed with qdot = 0.
  const ArmState& state() const { return s_; }

 private:
  template <int N>  // N > 0 fixes n (unrolled: a loop of run-time length becomes a memcpy call)
  void copy(const ArmState& s) {
    const Eigen::Index n = N > 0 ? N : s_.q.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      s_.q.data()[i] = s.q.data()[i];
      s_.qdot.data()[i] = s.qdot.data()[i];
    }
  }

  ArmState s_;
  bool known_ = false;
};

}  // namespace teleop
