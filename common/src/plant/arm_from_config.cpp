#include "teleop/plant/arm_from_config.hpp"

#include <mutex>
#include <optional>

#include "teleop/model/urdf_chain.hpp"
#include "teleop/util/array_eigen.hpp"

namespace teleop {

namespace {
SerialChain load_arm_chain(const ArmConfig& arm) {
  try {
    return load_urdf_chain(arm.urdf_path, arm.base_link, arm.tip_link);
  } catch (const ModelError& e) {
    throw ModelError(std::string("arm.urdf_path (") + arm.urdf_path + "): " + e.what());
  }
}
}  // namespace

ArmModel arm_model(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kLinear: return ArmModel::linear(static_cast<int>(arm.J.size()));
    case ArmModelKind::kChain: return ArmModel::chain(load_arm_chain(arm));
    case ArmModelKind::kTwoLink: break;
  }
  // A process builds the model ~8 times (arms, sides, loop cores); the base parameters' numerical
  // identification (~0.4 M instructions) runs once per (g, coriolis): the last model is kept
  // (ArmModel is immutable, its copies share the base parameters).
  static std::mutex mutex;
  static std::optional<ArmModel> last;
  const std::lock_guard<std::mutex> lock(mutex);
  if (!last || last->g() != arm.g || last->coriolis_form() != arm.coriolis) last = ArmModel::two_link(arm.g, arm.coriolis);
  return *last;
}

ParamVec arm_theta(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kLinear: return ArmModel::linear_theta(to_joint_vec(arm.J), to_joint_vec(arm.damping));
    case ArmModelKind::kChain: return load_arm_chain(arm).pi;
    case ArmModelKind::kTwoLink: break;
  }
  return ArmModel::two_link_theta(arm.m1, arm.m2, arm.l1, arm.l2);
}

ParamVec arm_base_theta(const ArmConfig& arm) {
  const ArmModel model = arm_model(arm);
  return model.base().reduce(arm_theta(arm));
}

}  // namespace teleop

namespace teleop {

NominalGravity::NominalGravity(const ArmConfig& arm, bool enabled)
    : on_(enabled && arm.model != ArmModelKind::kLinear), model_(arm_model(arm)), data_(model_), theta_(arm_theta(arm)) {}

JointVec NominalGravity::operator()(const JointVec& q) const {
  return on_ ? gravity(model_, data_, q, theta_) : JointVec::Zero(model_.joints());
}

}  // namespace teleop
