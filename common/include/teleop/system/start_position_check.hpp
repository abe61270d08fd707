#pragma once
// StartPositionCheck: the first arm state a loop core reads at tick 0 must lie within
// safety.start_tolerance_rad of the position the core starts from: the master's target starts at
// master.q0 (3.1's impedance model at rest), the slave's reference is master.q0 until the first
// q_m arrives. A real arm elsewhere would get a step command that saturates at once; instead the
// core latches a limit fault ("q_m_start" / "q_s_start") and holds the arm where it is (the fault
// hold around the reading, which passed every other check). A --join is not checked (skip()): the
// core starts from the arm's measured position instead (MasterLoopCore::join, SlaveLoopCore::join).
#include "teleop/system/safety_supervisor.hpp"
#include "teleop/types.hpp"

namespace teleop {

class StartPositionCheck {
 public:
  /// `what`: the fault's name ("q_m_start"), static storage; q0: the start position; tol >= 0.
  StartPositionCheck(const char* what, const JointVec& q0, double tol)
      : what_(what), lo_(q0.array() - tol), hi_(q0.array() + tol) {}
  /// Once, at the first tick whose state passed the checks: true if q is too far (latched).
  bool check(SafetySupervisor& s, double t, const JointVec& q) {
    if (done_) return false;
    done_ = true;
    return s.check_range(t, what_, q, lo_, hi_);
  }
  /// A --join: the first state is not compared with the start position (the core starts from it).
  void skip() { done_ = true; }

 private:
  const char* what_;
  JointVec lo_, hi_;
  bool done_ = false;
};

}  // namespace teleop
