#pragma once
// n values of a capacity-bounded vector (types.hpp) or std::array to / from a packed array of
// doubles, for the rows kept every tick (the fault log, the simulator's held link samples). N > 0
// fixes n == N at compile time (the copy unrolls: callers dispatch once on n == 2, the thesis's
// arm); N == 0 copies a run-time n, several times the cost of two moves.
#include "teleop/types.hpp"

namespace teleop {

/// dst[0, n) = v[0, n); returns dst + n.
template <int N, class V>
inline double* pack_values(double* dst, const V& v, int n) {
  if constexpr (N > 0) {  // as fixed-size Eigen maps: copied in SSE pairs (a loop of scalars may alias)
    Eigen::Map<Eigen::Matrix<double, N, 1>> to(dst);
    to = Eigen::Map<const Eigen::Matrix<double, N, 1>>(&v[0]);
    return dst + N;
  } else {
    for (int i = 0; i < n; ++i) dst[i] = v[i];
    return dst + n;
  }
}

/// v = src[0, n) (v resized to n: no allocation); returns src + n.
template <int N>
inline const double* unpack_values(const double* src, JointVec& v, int n) {
  const int m = N > 0 ? N : n;
  v.resize(m);
  for (int i = 0; i < m; ++i) v[i] = src[i];
  return src + m;
}

}  // namespace teleop
