#pragma once
// Safe-mode hold with damping (issue 6 §1, §2): tau = G_hat(q) + K_p (q_hold - q) - K_d qdot, with
// G_hat(q) from the frozen parameter estimate of the side's controller (4.1), passed in. With exact gravity and no external torque,
// V = 1/2 qdot^T M qdot + 1/2 (q_hold - q)^T K_p (q_hold - q) has dV/dt = -qdot^T K_d qdot <= 0
// (skew symmetry of Mdot - 2C, §2.2), so the arm comes to rest at q_hold. A state that is not
// finite gets zero torque (nothing sensible can be computed from it).
#include <cmath>

#include "teleop/types.hpp"

namespace teleop {

class HoldController {
 public:
  using JVec = JointVec;

  HoldController(const JVec& kp, const JVec& kd) : kp_(kp), kd_(kd) {}

  /// Actuator torque holding q_hold. g_hat: G_hat(q) from the frozen estimate; a non-finite one
  /// drops the gravity term (pure PD with damping) rather than poisoning the command.
  JVec torque(const JVec& q, const JVec& qdot, const JVec& q_hold, const JVec& g_hat) const {
    if (!q.allFinite() || !qdot.allFinite() || !q_hold.allFinite()) return JVec::Zero(q.size());
    JVec tau = kp_.cwiseProduct(q_hold - q) - kd_.cwiseProduct(qdot);
    if (g_hat.allFinite()) tau += g_hat;
    return tau;
  }

 private:
  JVec kp_, kd_;
};

}  // namespace teleop
