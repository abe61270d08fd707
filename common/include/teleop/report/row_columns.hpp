#pragma once
// A vector into a telemetry row's column (report/telemetry.hpp) and the loop cores' per-tick
// copies: dst takes src's size and values. n = 2 (the two-link arm) by one SSE pair, P = 5 by
// three moves, a fixed-size source by fixed-size moves, not Eigen's run-time-sized copy loop
// (~13 instructions for two joints, callgrind); any other size as Eigen assigns it.
#include "teleop/types.hpp"

namespace teleop {

/// dst = src for a contiguous src: a JointVec or ParamVec (a row's column, the core's own vectors)
/// from a vector of that type or a fixed-size one (the controllers' N = 2 outputs, P = 5 theta).
template <class Dst, class V>
inline void set_column(Dst& dst, const V& src) {
  constexpr int K = V::SizeAtCompileTime;
  if constexpr (K != Eigen::Dynamic) {
    dst.resize(K);
    Eigen::Map<Eigen::Matrix<double, K, 1>> to(dst.data());
    to = src;
  } else if (src.size() == 2) {
    dst.resize(2);
    Eigen::Map<Eigen::Vector2d> to(dst.data());
    to = Eigen::Map<const Eigen::Vector2d>(src.data());
  } else if (src.size() == 5) {  // P of the two-link arm (4.3)
    dst.resize(5);
    Eigen::Map<Eigen::Matrix<double, 5, 1>> to(dst.data());
    to = Eigen::Map<const Eigen::Matrix<double, 5, 1>>(src.data());
  } else {
    dst = src;
  }
}

/// dst = -src (tau_m = -tau_actuator, 2.15).
inline void set_column_negated(JointVec& dst, const JointVec& src) {
  if (src.size() == 2) {
    dst.resize(2);
    Eigen::Map<Eigen::Vector2d> to(dst.data());
    to = -Eigen::Map<const Eigen::Vector2d>(src.data());
  } else {
    dst = -src;
  }
}

/// dst = a - b (e_ps = q_s - q_ref, 3.21); a and b have the same size.
inline void set_column_difference(JointVec& dst, const JointVec& a, const JointVec& b) {
  if (a.size() == 2 && b.size() == 2) {
    dst.resize(2);
    Eigen::Map<Eigen::Vector2d> to(dst.data());
    to = Eigen::Map<const Eigen::Vector2d>(a.data()) - Eigen::Map<const Eigen::Vector2d>(b.data());
  } else {
    dst = a - b;
  }
}

}  // namespace teleop
