#pragma once
// A serial chain of revolute joints (Pinocchio's Model/Data shape) and its rigid-body dynamics
// M(q) qddot + C(q, qdot) qdot + G(q) = tau (2.10), linear in the standard parameters pi (2.6).
//
// Frames: joint i's frame is the URDF child-link frame of the i-th movable joint (fixed joints
// folded in). Its pose in the parent joint's frame at q is (R0_i Rot(axis_i, q_i), p0_i).
// Link i is every body rigidly attached to joint i's frame up to the next movable joint.
// Standard parameters of link i in joint i's frame (Atkeson, An, Hollerbach 1986):
//   pi_i = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]
// with I the inertia tensor (tensor elements, I_xy = -int x y dm) about the frame origin.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "teleop/types.hpp"

namespace teleop {

/// The immutable chain: kinematics, true parameters and limits (urdf_chain.hpp loads it).
struct SerialChain {
  std::string name;                          // the URDF robot name
  int n = 0;                                 // movable joints, 1..kMaxJoints
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // in the base frame (m/s^2)
  std::vector<std::string> joint_names;      // n movable joints, base to tip
  std::array<Eigen::Matrix3d, kMaxJoints> R0;    // rotation parent joint frame -> joint i frame at q = 0
  std::array<Eigen::Vector3d, kMaxJoints> p0;    // origin of joint i's frame in the parent joint frame
  std::array<Eigen::Vector3d, kMaxJoints> axis;  // unit joint axis in joint i's frame
  ParamVec pi;                               // 10 n true standard parameters (the URDF's inertials)
  JointVec q_min, q_max, qdot_max, tau_max;  // <limit> tags (continuous joints: -inf, +inf)
  int params() const { return kLinkInertialParams * n; }
};

/// A spatial vector [angular; linear] (Featherstone's convention), in one joint frame.
using Spatial = Eigen::Matrix<double, 6, 1>;

/// Preallocated workspace for one chain; no method allocates after construction.
struct ChainData {
  explicit ChainData(const SerialChain& chain);
  std::array<Eigen::Matrix3d, kMaxJoints> R;   // rotation parent -> joint i frame at the current q
  std::array<Spatial, kMaxJoints> v, v_o, a_o, f;  // velocity, reference velocity and acceleration, force
  Eigen::Matrix<double, 6, kLinkInertialParams> A, F;  // one link's force regressor, and F moved down the chain
  JointVec zero, unit, tau, g, qddot, rhs;
  JointMat M, C;
  RegressorMat Y;
  Eigen::LDLT<JointMat> ldlt;
};

/// Y(q, qdot, qdot_o, qddot_o) with Y pi = M qddot_o + C(q, qdot) qdot_o + G (contract's sign):
/// the Slotine-Li / Niemeyer-Slotine recursive Newton-Euler with two velocities (Slotine & Li 1987,
/// Niemeyer & Slotine 1991), C the Christoffel-consistent factorisation (Mdot - 2C skew, Property 2).
const RegressorMat& chain_regressor(const SerialChain&, ChainData&, const JointVec& q, const JointVec& qdot,
                                    const JointVec& qdot_o, const JointVec& qddot_o);
/// The same recursion with the parameters pi applied: M qddot_o + C(q, qdot) qdot_o + G.
const JointVec& chain_inverse_dynamics(const SerialChain&, ChainData&, const JointVec& q, const JointVec& qdot,
                                       const JointVec& qdot_o, const JointVec& qddot_o, const ParamVec& pi);
/// M(q), symmetric positive definite (Property 1): columns by unit accelerations.
const JointMat& chain_inertia(const SerialChain&, ChainData&, const JointVec& q, const ParamVec& pi);
/// C(q, qdot), columns C e_k by the two-velocity recursion (Mdot - 2C skew, Property 2).
const JointMat& chain_coriolis(const SerialChain&, ChainData&, const JointVec& q, const JointVec& qdot,
                               const ParamVec& pi);
/// G(q): the gradient of the potential energy.
const JointVec& chain_gravity(const SerialChain&, ChainData&, const JointVec& q, const ParamVec& pi);
/// qddot = M^-1 (tau - C qdot - G) by an LDLT of M (without G: the target model, G_d = 0). A model
/// that load_urdf_chain accepted (and a target.theta the config accepted) has M positive definite at
/// chain_sample_configurations; should M still not be at some q (an LDLT pivot <= 0), qddot is NaN,
/// never a silent 0: the loops' non-finite checks then fault (safety_supervisor.hpp).
const JointVec& chain_forward_dynamics(const SerialChain&, ChainData&, const JointVec& q, const JointVec& qdot,
                                       const JointVec& tau, const ParamVec& pi, bool with_gravity = true);

/// The range the samples of q are drawn from: the joint limits, [-pi, pi] for a continuous joint.
void chain_sample_range(const SerialChain&, JointVec& lo, JointVec& hi);
/// The configurations of the load-time checks: the middle of chain_sample_range, then count - 1
/// uniform draws in it from a fixed seed (deterministic).
std::vector<JointVec> chain_sample_configurations(const SerialChain&, int count = 64);

/// Where M(q) with the parameters pi is not positive definite at a sample configuration.
struct SingularInertia {
  int joint = -1;  ///< the joint that moves no mass: the largest entry of M's null direction; -1: M is PD
  JointVec q;      ///< the first sample configuration where M is not positive definite
};
/// M(q) is positive definite when its smallest eigenvalue exceeds 1e-10 times its largest (the
/// property of 2.10 that forward dynamics needs), checked at every chain_sample_configurations q.
SingularInertia chain_singular_inertia(const SerialChain&, const ParamVec& pi);

}  // namespace teleop
