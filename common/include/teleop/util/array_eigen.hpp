#pragma once
// Conversions between the config/telemetry lists and the core's Eigen vectors.
#include <array>
#include <cstddef>

#include "teleop/types.hpp"

namespace teleop {

template <std::size_t K>
Vec<static_cast<int>(K)> to_vec(const std::array<double, K>& a) {
  return Eigen::Map<const Vec<static_cast<int>(K)>>(a.data());
}

template <std::size_t K, class V>
void copy_to(std::array<double, K>& dst, const V& src) {
  for (std::size_t i = 0; i < K; ++i) dst[i] = src(static_cast<int>(i));
}

/// Telemetry's run-time-sized columns (report/telemetry.hpp): take src's size and values.
template <class V>
void copy_to(JointVec& dst, const V& src) {
  dst = src;
}
template <class V>
void copy_to(ParamVec& dst, const V& src) {
  dst = src;
}

/// A config list (std::array or std::vector of double) as a run-time-sized joint vector (types.hpp).
/// The list's length is the joint count n; the config loader has checked it against the model.
template <class List>
JointVec to_joint_vec(const List& list) {
  JointVec v(static_cast<Eigen::Index>(list.size()));
  for (std::size_t i = 0; i < list.size(); ++i) v(static_cast<Eigen::Index>(i)) = list[i];
  return v;
}

/// A config list as a run-time-sized parameter vector (length P of the arm's parameterisation).
template <class List>
ParamVec to_param_vec(const List& list) {
  ParamVec v(static_cast<Eigen::Index>(list.size()));
  for (std::size_t i = 0; i < list.size(); ++i) v(static_cast<Eigen::Index>(i)) = list[i];
  return v;
}

}  // namespace teleop
