#pragma once
// Private to system/: the loop cores' energy bookkeeping (E_m, E_s: the integral of tau . qdot).
#include <cmath>

#include "teleop/types.hpp"

namespace teleop::system_detail {

/// tau . qdot if both are finite (else false: the tick adds nothing). n = 2 as two products and
/// one sum, the same operations (and bits) as Eigen's one-packet dot; other n by Eigen.
inline bool finite_power(const JointVec& tau, const JointVec& qdot, double& power) {
  if (tau.size() == 2 && qdot.size() == 2) {
    const double p0 = tau[0] * qdot[0], p1 = tau[1] * qdot[1];
    if (!(std::isfinite(tau[0]) & std::isfinite(tau[1]) & std::isfinite(qdot[0]) & std::isfinite(qdot[1])))
      return false;
    power = p0 + p1;
    return true;
  }
  if (!tau.allFinite() || !qdot.allFinite()) return false;
  power = tau.dot(qdot);
  return true;
}

}  // namespace teleop::system_detail
