#pragma once
// Conversions between the config/telemetry std::arrays and the core's fixed-size Eigen vectors.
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

}  // namespace teleop
