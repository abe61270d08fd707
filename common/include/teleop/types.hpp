#pragma once
// Fixed-size linear-algebra aliases shared by the whole control core.
#include <Eigen/Core>

namespace teleop {

/// Maximum number of joints any wire message can carry (idl/ uses the same bound).
constexpr int kMaxJoints = 16;

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;
template <int R, int C>
using Mat = Eigen::Matrix<double, R, C>;

/// Environment parameter vector theta_ext = [B, K, C] (2.7, 4.2).
constexpr int kEnvParams = 3;
using EnvVec = Vec<kEnvParams>;

}  // namespace teleop
