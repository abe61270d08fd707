#pragma once
// The arm model and its true parameters from the config's arm section (master and slave identical).
#include "teleop/config/experiment_config.hpp"
#include "teleop/model/arm_model.hpp"

namespace teleop {

/// arm.model two_link: ArmModel::two_link(arm.g, arm.coriolis); linear: ArmModel::linear(n), n = length of arm.J;
/// urdf: ArmModel::chain of load_urdf_chain(arm.urdf_path, arm.base_link, arm.tip_link).
/// Throws ModelError naming arm.urdf_path and the file when the chain does not load.
ArmModel arm_model(const ArmConfig& arm);
/// The true theta of that model: (4.3) from the masses and lengths, [J; B] of the linear plant,
/// or the chain's standard parameters (its URDF inertials).
ParamVec arm_theta(const ArmConfig& arm);
/// The true base parameters theta_b = base().reduce(theta) the adaptive laws start from (= theta for
/// two_link and linear).
ParamVec arm_base_theta(const ArmConfig& arm);

}  // namespace teleop

namespace teleop {

/// G(q) of the nominal arm (4.1) for the comparison controllers' gravity compensation, or zero
/// (linear plant, or compensation off).
class NominalGravity {
 public:
  NominalGravity(const ArmConfig& arm, bool enabled);
  JointVec operator()(const JointVec& q) const;

 private:
  bool on_;
  ArmModel model_;
  mutable ArmData data_;  // workspace of the const evaluation
  ParamVec theta_;
};

}  // namespace teleop
