#include "teleop/config/arm_size.hpp"

namespace teleop {

int arm_joint_count(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kTwoLink: return 2;  // the thesis's planar arm (4.3)
    case ArmModelKind::kLinear: return static_cast<int>(arm.J.size());  // J = diag(arm.J) (6.9)
  }
  return 0;
}

int arm_param_count(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kTwoLink: return 5;  // theta = [th1..th5] (4.3)
    case ArmModelKind::kLinear: return 2 * arm_joint_count(arm);  // theta = [J, damping]
  }
  return 0;
}

bool adapts_arm_params(ControllerType type) {
  return type == ControllerType::kArc || type == ControllerType::kHashemzadeh;
}

}  // namespace teleop
