#pragma once
// The thesis's planar two-link arm with point masses at the link ends (2.10, 4.1, 4.3).
#include "teleop/config/experiment_config.hpp"
#include "teleop/model/arm_model.hpp"

namespace teleop {

class TwoLinkArm final : public ArmModel<2, 5> {
 public:
  /// g: gravity (m/s^2); form: which C(q, qdot) (digest C2). The regressor matches the form.
  explicit TwoLinkArm(double g = 9.81, CoriolisForm form = CoriolisForm::kChristoffel);

  /// theta = [l2^2 m2 + l1^2 (m1+m2), l1 l2 m2, l2^2 m2, l2 m2, l1 (m1+m2)] (4.3).
  static PVec theta_from(double m1, double m2, double l1, double l2);
  static PVec theta_from(const ArmConfig& arm) { return theta_from(arm.m1, arm.m2, arm.l1, arm.l2); }

  JMat inertia(const JVec& q, const PVec& theta) const override;                        // M (4.1)
  JMat coriolis(const JVec& q, const JVec& qdot, const PVec& theta) const override;     // C (4.1 / C2)
  JVec gravity(const JVec& q, const PVec& theta) const override;                        // G (4.1, C1)
  Regressor regressor(const JVec& q, const JVec& qdot, const JVec& qdot_o,
                      const JVec& qddot_o) const override;                              // Y (4.3, 3.10)
  /// Fused closed form of M^-1 (tau - C qdot - G): two sincos calls and an explicit 2x2 solve.
  JVec forward_dynamics(const JVec& q, const JVec& qdot, const JVec& tau, const PVec& theta,
                        bool with_gravity = true) const override;

  double g() const { return g_; }
  CoriolisForm form() const { return form_; }

 private:
  double g_;
  CoriolisForm form_;
};

}  // namespace teleop
