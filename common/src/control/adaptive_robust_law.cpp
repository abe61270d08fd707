#include "teleop/control/adaptive_robust_law.hpp"

#include <stdexcept>
#include <string>

#include "teleop/control/sign_function.hpp"

namespace teleop {

namespace {
void need_size(const char* what, long got, int want) {
  if (got != want)
    throw std::invalid_argument(std::string("AdaptiveRobustLaw: ") + what + " has " + std::to_string(got) +
                                " entries, the arm model needs " + std::to_string(want));
}
}  // namespace

AdaptiveRobustLaw::AdaptiveRobustLaw(const ArmModel& model, const Gains& gains, const ParamVec& theta_hat0)
    : model_(model),
      data_(model_),
      gains_(gains),
      theta_hat_(theta_hat0),
      rate_(ParamVec::Zero(model.base_params())),
      Y_th_(RegressorMat::Zero(model.joints(), model.base_params())) {
  const int n = model.joints(), P = model.base_params();  // P_b: the adapted base parameters
  need_size("K2", gains.K2.size(), n);
  need_size("Kd", gains.Kd.size(), n);
  need_size("gamma", gains.gamma.size(), P);
  need_size("theta_hat0", theta_hat0.size(), P);
  if (gains.projection) {
    need_size("projection.min", gains.projection->lo.size(), P);
    need_size("projection.max", gains.projection->hi.size(), P);
  }
}

AdaptiveRobustLaw::Output AdaptiveRobustLaw::step(const JointVec& q, const JointVec& qdot, const JointVec& qdot_o,
                                                  const JointVec& qddot_o, double dt) {
  Y_th_ = -base_regressor(model_, data_, q, qdot, qdot_o, qddot_o);  // (3.10): Y_th theta_b = -(M a + C v + G)
  Output out;
  out.delta = qdot - qdot_o;
  if (gains_.order == UpdateOrder::kUpdateFirst) {
    adapt(out.delta, dt);
    feedback(out.delta, out.u);
  } else {
    feedback(out.delta, out.u);
    adapt(out.delta, dt);
  }
  return out;
}

void AdaptiveRobustLaw::adapt(const JointVec& delta, double dt) {
  const double s = gains_.sign == AdaptiveLawSign::kResolved ? 1.0 : -1.0;
  rate_.noalias() = Y_th_.transpose().lazyProduct(delta);
  rate_ = s * gains_.gamma.cwiseProduct(rate_);  // (3.17), sign per C3
  if (gains_.projection) {
    project_box_diagonal(theta_hat_, rate_, *gains_.projection);  // Proj(Gamma Y^T delta), Gamma diagonal
    theta_hat_ += dt * rate_;
    clip_to_box(theta_hat_, *gains_.projection);
  } else {
    theta_hat_ += dt * rate_;
  }
}

void AdaptiveRobustLaw::feedback(const JointVec& delta, JointVec& u) const {
  const int n = static_cast<int>(delta.size());
  u.noalias() = Y_th_.lazyProduct(theta_hat_);
  for (int i = 0; i < n; ++i)
    u(i) = (u(i) + gains_.K2(i) * delta(i)) + gains_.Kd(i) * robust_switch(delta(i), gains_.boundary_layer);
}

}  // namespace teleop
