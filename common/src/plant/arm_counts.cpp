#include "teleop/plant/arm_counts.hpp"

#include "teleop/plant/arm_from_config.hpp"

namespace teleop {

int arm_joint_count(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kLinear: return static_cast<int>(arm.J.size());
    case ArmModelKind::kChain: return arm_model(arm).joints();
    case ArmModelKind::kTwoLink: break;
  }
  return 2;
}

int arm_param_count(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kLinear: return 2 * static_cast<int>(arm.J.size());
    case ArmModelKind::kChain: return arm_model(arm).base_params();
    case ArmModelKind::kTwoLink: break;
  }
  return 5;
}

}  // namespace teleop
