#pragma once
// Tests only: an arm model with a workspace of its own whose evaluations return copies, so that
// test expressions read like the equations. Converts to the ArmModel the classes take.
#include "teleop/model/arm_model.hpp"

namespace teleop::test {

class ModelEval {
 public:
  explicit ModelEval(const ArmModel& m) : model_(m), data_(model_) {}
  operator const ArmModel&() const { return model_; }
  const ArmModel& model() const { return model_; }

  JointMat inertia(const JointVec& q, const ParamVec& th) const { return teleop::inertia(model_, data_, q, th); }
  JointMat coriolis(const JointVec& q, const JointVec& qd, const ParamVec& th) const {
    return teleop::coriolis(model_, data_, q, qd, th);
  }
  JointVec gravity(const JointVec& q, const ParamVec& th) const { return teleop::gravity(model_, data_, q, th); }
  JointVec forward_dynamics(const JointVec& q, const JointVec& qd, const JointVec& tau, const ParamVec& th,
                            bool with_gravity = true) const {
    return teleop::forward_dynamics(model_, data_, q, qd, tau, th, with_gravity);
  }
  /// Y with Y theta = M a + C v + D v + G (arm_model.hpp).
  RegressorMat regressor(const JointVec& q, const JointVec& qd, const JointVec& v, const JointVec& a) const {
    return teleop::regressor(model_, data_, q, qd, v, a);
  }

 private:
  ArmModel model_;
  mutable ArmData data_;
};

/// The tests' true theta of the thesis's two-link arm (4.3): m1 = 4, m2 = 0.5, l1 = l2 = 0.5.
inline const ParamVec kTwoLinkTheta = ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5);

}  // namespace teleop::test
