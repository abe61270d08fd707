#pragma once
// Compile-time joint counts of the hot path (issue 9, the simulator). The control blocks that run
// every period are templates on N: N = 2 is the thesis's two-link arm (§4.3) on fixed-size Eigen
// types, P = 5 parameters (4.3); N = kDynamicJoints is every arm (two_link, linear, chain) on the
// run-time-sized types of types.hpp, capacity kMaxJoints. The two are explicitly instantiated in
// the blocks' .cpp files and chosen once at construction from the arm model (kTwoLink -> 2).
#include <type_traits>

#include "teleop/types.hpp"

namespace teleop {

constexpr int kDynamicJoints = Eigen::Dynamic;
/// The fixed-size instantiation: the planar two-link arm (2.10, 4.1).
constexpr int kTwoLinkN = 2;

/// P of an instantiation: 5 for the two-link arm (4.3), run-time sized otherwise.
template <int N>
constexpr int kParamsOf = N == kTwoLinkN ? 5 : Eigen::Dynamic;

template <int N>
using JointVecN = Eigen::Matrix<double, N, 1, Eigen::ColMajor, N == Eigen::Dynamic ? kMaxJoints : N, 1>;
template <int N>
using JointMatN = Eigen::Matrix<double, N, N, Eigen::ColMajor, N == Eigen::Dynamic ? kMaxJoints : N,
                                N == Eigen::Dynamic ? kMaxJoints : N>;
template <int N>
using JointMaskN = Eigen::Matrix<bool, N, 1, Eigen::ColMajor, N == Eigen::Dynamic ? kMaxJoints : N, 1>;
template <int N>
using ParamVecN = Eigen::Matrix<double, kParamsOf<N>, 1, Eigen::ColMajor,
                                N == Eigen::Dynamic ? kMaxArmParams : kParamsOf<N>, 1>;
template <int N>
using RegressorMatN = Eigen::Matrix<double, N, kParamsOf<N>, Eigen::ColMajor, N == Eigen::Dynamic ? kMaxJoints : N,
                                    N == Eigen::Dynamic ? kMaxArmParams : kParamsOf<N>>;

static_assert(std::is_same_v<JointVecN<kDynamicJoints>, JointVec>);
static_assert(std::is_same_v<JointMatN<kDynamicJoints>, JointMat>);
static_assert(std::is_same_v<ParamVecN<kDynamicJoints>, ParamVec>);
static_assert(std::is_same_v<RegressorMatN<kDynamicJoints>, RegressorMat>);
static_assert(std::is_same_v<JointMaskN<kDynamicJoints>, JointMask>);

/// v as a vector of N entries (N = 2: the first two; the caller has checked the size).
template <int N, class V>
JointVecN<N> to_n(const V& v) {
  if constexpr (N == Eigen::Dynamic) {
    return v;
  } else {
    JointVecN<N> r;
    for (int i = 0; i < N; ++i) r(i) = v(i);
    return r;
  }
}

}  // namespace teleop
