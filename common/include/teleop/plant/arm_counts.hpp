#pragma once
// n and P of an experiment's arm from its config (wave-2 convention; confign owns the config-side
// versions: when theirs merges, these two become the urdf branch of theirs).
#include "teleop/config/experiment_config.hpp"

namespace teleop {

/// n: two_link 2, linear the length of arm.J, urdf the chain's movable joints (loads the URDF once).
int arm_joint_count(const ArmConfig& arm);
/// P_b: the length of the adapted parameter lists (gamma, theta_hat0, projection): two_link 5, linear
/// 2 n, urdf the chain's base parameters (model/base_parameters.hpp; 6 for two_link.urdf, 43 for panda.urdf).
int arm_param_count(const ArmConfig& arm);

}  // namespace teleop
