#include "teleop/plant/arm_from_config.hpp"

#include "teleop/util/array_eigen.hpp"

namespace teleop {

ArmModel arm_model(const ArmConfig& arm) {
  if (arm.model == ArmModelKind::kLinear) return ArmModel::linear(static_cast<int>(arm.J.size()));
  return ArmModel::two_link(arm.g, arm.coriolis);
}

ParamVec arm_theta(const ArmConfig& arm) {
  if (arm.model == ArmModelKind::kLinear) return ArmModel::linear_theta(to_joint_vec(arm.J), to_joint_vec(arm.damping));
  return ArmModel::two_link_theta(arm.m1, arm.m2, arm.l1, arm.l2);
}

}  // namespace teleop

namespace teleop {

NominalGravity::NominalGravity(const ArmConfig& arm, bool enabled)
    : on_(enabled && arm.model == ArmModelKind::kTwoLink), model_(arm_model(arm)), data_(model_), theta_(arm_theta(arm)) {}

JointVec NominalGravity::operator()(const JointVec& q) const {
  return on_ ? gravity(model_, data_, q, theta_) : JointVec::Zero(model_.joints());
}

}  // namespace teleop
