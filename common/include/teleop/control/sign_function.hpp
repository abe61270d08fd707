#pragma once
// sgn(delta) of the robust term (3.12, 3.28), or the boundary-layer sat(delta / phi) (digest 10).
#include <algorithm>

namespace teleop {

/// phi <= 0: the discontinuous sgn; phi > 0: saturation with boundary layer width phi.
inline double robust_switch(double delta, double phi) {
  if (phi > 0.0) return std::clamp(delta / phi, -1.0, 1.0);
  return (delta > 0.0) - (delta < 0.0);
}

}  // namespace teleop
