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

template <int N>
AdaptiveRobustLawT<N>::AdaptiveRobustLawT(const ArmModel& model, const Gains& gains, const ParamVec& theta_hat0)
    : arm_(model), gains_(gains) {
  const int n = model.joints(), P = model.base_params();  // P_b: the adapted base parameters
  need_size("K2", gains.K2.size(), n);
  need_size("Kd", gains.Kd.size(), n);
  need_size("gamma", gains.gamma.size(), P);
  need_size("theta_hat0", theta_hat0.size(), P);
  if (gains.projection) {
    need_size("projection.min", gains.projection->lo.size(), P);
    need_size("projection.max", gains.projection->hi.size(), P);
    lo_ = gains.projection->lo;
    hi_ = gains.projection->hi;
  }
  K2_ = gains.K2;
  Kd_ = gains.Kd;
  gamma_ = gains.gamma;
  theta_hat_ = theta_hat0;
  rate_ = PVec::Zero(P);
  Y_th_ = RegressorMatN<N>::Zero(n, P);
}

template <int N>
typename AdaptiveRobustLawT<N>::Output AdaptiveRobustLawT<N>::step(const JVec& q, const JVec& qdot,
                                                                     const JVec& qdot_o, const JVec& qddot_o,
                                                                     double dt) {
  Y_th_ = -arm_.base_regressor(q, qdot, qdot_o, qddot_o);  // (3.10): Y_th theta_b = -(M a + C v + G)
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

template <int N>
void AdaptiveRobustLawT<N>::adapt(const JVec& delta, double dt) {
  const double s = gains_.sign == AdaptiveLawSign::kResolved ? 1.0 : -1.0;
  rate_.noalias() = Y_th_.transpose().lazyProduct(delta);
  rate_ = s * gamma_.cwiseProduct(rate_);  // (3.17), sign per C3
  if (gains_.projection) {
    project_box_diagonal(theta_hat_, rate_, lo_, hi_);  // Proj(Gamma Y^T delta), Gamma diagonal
    theta_hat_ += dt * rate_;
    clip_to_box(theta_hat_, lo_, hi_);
  } else {
    theta_hat_ += dt * rate_;
  }
}

template <int N>
void AdaptiveRobustLawT<N>::feedback(const JVec& delta, JVec& u) const {
  const int n = static_cast<int>(delta.size());
  u.noalias() = Y_th_.lazyProduct(theta_hat_);
  for (int i = 0; i < n; ++i)
    u(i) = (u(i) + K2_(i) * delta(i)) + Kd_(i) * robust_switch(delta(i), gains_.boundary_layer);
}

template class AdaptiveRobustLawT<kTwoLinkN>;
template class AdaptiveRobustLawT<kDynamicJoints>;

}  // namespace teleop
