#pragma once
// Safe-mode hold with damping (issue 6 §1, §2): tau = G_hat(q) + K_p (q_hold - q) - K_d qdot, with
// G_hat(q) from the frozen parameter estimate of the side's controller (4.1), passed in. With exact gravity and no external torque,
// V = 1/2 qdot^T M qdot + 1/2 (q_hold - q)^T K_p (q_hold - q) has dV/dt = -qdot^T K_d qdot <= 0
// (skew symmetry of Mdot - 2C, §2.2), so the arm comes to rest at q_hold. A state that is not
// finite, or beyond run.divergence_bound (a broken reading: 1e6 rad), gets zero torque: nothing
// sensible can be computed from it, and K_p (q_hold - q) would be a full-torque command.
#include <cmath>
#include <limits>

#include "teleop/types.hpp"

namespace teleop {

class HoldController {
 public:
  using JVec = JointVec;

  /// `bound`: the largest |q_j|, |qdot_j| a state can have and still be held from (run.divergence_bound).
  HoldController(const JVec& kp, const JVec& kd, double bound = std::numeric_limits<double>::max())
      : kp_(kp), kd_(kd), bound_(bound) {}

  /// Actuator torque holding q_hold. g_hat: G_hat(q) from the frozen estimate; a non-finite one
  /// drops the gravity term (pure PD with damping) rather than poisoning the command.
  JVec torque(const JVec& q, const JVec& qdot, const JVec& q_hold, const JVec& g_hat) const {
    if (!within(q) || !within(qdot) || !q_hold.allFinite()) return JVec::Zero(q.size());
    JVec tau = kp_.cwiseProduct(q_hold - q) - kd_.cwiseProduct(qdot);
    if (g_hat.allFinite()) tau += g_hat;
    return tau;
  }

 private:
  bool within(const JVec& x) const {  // every |x_j| <= bound_: false for NaN, and for +-inf (bound_ finite)
    bool ok = true;
    for (Eigen::Index j = 0; j < x.size(); ++j) ok &= std::fabs(x(j)) <= bound_;
    return ok;
  }
  JVec kp_, kd_;
  double bound_;
};

}  // namespace teleop
