#pragma once
// Linear-algebra aliases shared by the whole control core.
//
// Arms have n joints fixed at load time (the model's), 1 <= n <= kMaxJoints. Joint-space and
// parameter-space quantities are Eigen matrices of run-time size with a compile-time capacity:
// they live on the stack (or inside their owner), so no operation on them allocates, whatever n is.
#include <Eigen/Core>

namespace teleop {

/// Maximum number of joints any arm model, config vector or wire message can carry (idl/ uses it too).
constexpr int kMaxJoints = 16;
/// Standard inertial parameters per link: m, m c (3), inertia about the joint frame origin (6).
constexpr int kLinkInertialParams = 10;
/// Maximum length of an arm's parameter vector theta (10 per link of a 16-joint chain).
constexpr int kMaxArmParams = kLinkInertialParams * kMaxJoints;

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;
template <int R, int C>
using Mat = Eigen::Matrix<double, R, C>;

/// q, qdot, tau, ...: n entries (n = the arm model's joints).
using JointVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;
/// M(q), C(q, qdot), gains: n x n.
using JointMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxJoints, kMaxJoints>;
/// [q; qdot] of an arm for the integrators: 2 n entries.
using JointStateVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 2 * kMaxJoints, 1>;
/// Per-joint flags (in_contact).
using JointMask = Eigen::Matrix<bool, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;
/// theta, theta_hat, Gamma's diagonal: P entries (P = the model's parameter count).
using ParamVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxArmParams, 1>;
/// Y(q, qdot, qdot_o, qddot_o): n x P.
using RegressorMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxJoints, kMaxArmParams>;

/// Which C(q, qdot) the two-link model uses (digest C2).
enum class CoriolisForm { kChristoffel, kPrinted };

/// Which plant the arms are (master and slave identical); ArmModel (model/arm_model.hpp).
enum class ArmModelKind {
  kTwoLink,  ///< the planar two-link arm of §4.3, (2.10)
  kLinear,   ///< decoupled J qddot + B qdot = tau per joint, the plants of §6.1 (6.8), (6.9)
  kChain,    ///< a serial chain of revolute joints from a URDF (model/serial_chain.hpp, arm.model urdf)
};

/// Environment parameter vector theta_ext = [B, K, C] (2.7, 4.2).
constexpr int kEnvParams = 3;
using EnvVec = Vec<kEnvParams>;

}  // namespace teleop
