#pragma once
// Private to system/: the loop cores' energy bookkeeping (E_m, E_s: the integral of tau . qdot).
#include <cmath>
#include <cstring>
#include <limits>

#include "teleop/types.hpp"

namespace teleop::system_detail {

/// tau . qdot if both are finite (else false: the tick adds nothing). n = 2 as two products and
/// one sum, the same operations (and bits) as Eigen's one-packet dot, the four finiteness tests
/// as one SSE2 compare (|x| <= DBL_MAX: false for inf and NaN); other n by Eigen.
inline bool finite_power(const JointVec& tau, const JointVec& qdot, double& power) {
  if (tau.size() == 2 && qdot.size() == 2) {
    typedef double V2 __attribute__((vector_size(16)));  // GCC/Clang vector types
    typedef long long M2 __attribute__((vector_size(16)));
    V2 t, q;
    std::memcpy(&t, tau.data(), sizeof t);
    std::memcpy(&q, qdot.data(), sizeof q);
    const M2 abs_mask = ~(M2)(V2){-0.0, -0.0};
    const V2 big = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    const M2 finite = ((V2)((M2)t & abs_mask) <= big) & ((V2)((M2)q & abs_mask) <= big);
    if ((finite[0] & finite[1]) == 0) return false;
    const V2 p = t * q;
    power = p[0] + p[1];
    return true;
  }
  if (!tau.allFinite() || !qdot.allFinite()) return false;
  power = tau.dot(qdot);
  return true;
}

}  // namespace teleop::system_detail
