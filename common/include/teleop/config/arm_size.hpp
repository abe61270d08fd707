#pragma once
// The sizes of an experiment: n joints and P arm parameters, from the arm section alone.
// The config loader sizes every per-joint list (JointList) to n and every parameter list
// (ParamList) to P with these (experiment_config.hpp).
#include "teleop/config/experiment_config.hpp"
#include "teleop/model/serial_chain.hpp"

namespace teleop {

/// n: two_link 2 (4.3); linear the length of arm.J (6.9); urdf the chain's movable joints
/// (arm.urdf_path must be absolute: the loader makes it so when the arm section ends).
int arm_joint_count(const ArmConfig& arm);

/// P, the length of the adapted theta: two_link 5 (4.3); linear 2n, theta = [J, damping]; urdf the
/// chain's base parameters P_b (base_parameters.hpp: 6 for two_link.urdf, 43 for panda.urdf).
int arm_param_count(const ArmConfig& arm);

/// The length of target.theta, the theta of the target's M_d, C_d (3.3, digest 5) as the model takes
/// it: two_link 5 and linear 2n (= P); urdf the chain's 10 n standard parameters (serial_chain.hpp:
/// per link [m, m c, I], the values a URDF's <inertial> gives), not the regrouped base parameters.
int arm_target_param_count(const ArmConfig& arm);

/// The chain of an arm.model urdf arm, as load_urdf_chain read it (loaded once, shared).
const SerialChain& arm_chain(const ArmConfig& arm);

/// The arm's true values of the P adapted parameters, the estimates' start when theta_hat0 is null:
/// two_link theta of (4.3) from m1, m2, l1, l2; linear [J, damping] (6.9); urdf the base parameters
/// theta_b of the URDF's inertials (what arm_base_theta gives the adaptive laws, base_parameters.hpp).
ParamList arm_true_params(const ArmConfig& arm);

/// The base-parameter count of ArmModel::two_link(g, form): 5 for g > 0; at g = 0 the gravity
/// parameters th4, th5 of (4.3) leave the regressor and it is 3 (computed once per (g, form)).
int two_link_base_param_count(double g, CoriolisForm form);

/// True when the bilateral controller adapts the arm's parameters (arc (3.12)/(3.28), hashemzadeh
/// (6.13)): only then are the parameter lists (gamma, theta_hat0, projection, hashemzadeh
/// gamma_m/gamma_s) sized to P and target.theta to arm_target_param_count; wave and tdpa use none
/// of them and keep them as written.
bool adapts_arm_params(ControllerType type);

}  // namespace teleop
