#pragma once
// dst = src for the capacity-bounded vectors of types.hpp, element by element. Eigen's own copy
// of a run-time-sized vector calls memmove, which costs more than copying a few joints; the loop
// below the compiler unrolls in place. For copies on the control path (telemetry rows, link samples).
#include "teleop/types.hpp"

namespace teleop {

template <class V>
inline void assign_bounded(V& dst, const V& src) {
  const Eigen::Index n = src.size();
  dst.resize(n);
  typename V::Scalar* d = dst.data();
  const typename V::Scalar* s = src.data();
  for (Eigen::Index i = 0; i < n; ++i) d[i] = s[i];
}

}  // namespace teleop
