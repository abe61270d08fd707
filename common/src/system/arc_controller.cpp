#include "teleop/system/arc_controller.hpp"

#include <limits>

#include "teleop/report/row_columns.hpp"
#include "teleop/util/array_eigen.hpp"

namespace teleop {

JointVec gravity_of_estimate(const ArmModel& model, const JointVec& q, const ParamVec& theta) {
  if (!theta.allFinite()) return JointVec::Constant(model.joints(), std::numeric_limits<double>::quiet_NaN());
  ArmData data(model);  // on a hold only: a workspace of its own keeps the controllers' const
  return base_gravity(model, data, q, theta);  // theta: the base parameters the laws adapt
}

std::unique_ptr<ArcMaster> make_arc_master(const ExperimentConfig& cfg, double dt) {
  if (cfg.arm.model == ArmModelKind::kTwoLink) return std::make_unique<ArcMasterT<kTwoLinkN>>(cfg, dt);
  return std::make_unique<ArcMasterT<kDynamicJoints>>(cfg, dt);
}

std::unique_ptr<ArcSlave> make_arc_slave(const ExperimentConfig& cfg, double dt) {
  if (cfg.arm.model == ArmModelKind::kTwoLink) return std::make_unique<ArcSlaveT<kTwoLinkN>>(cfg, dt);
  return std::make_unique<ArcSlaveT<kDynamicJoints>>(cfg, dt);
}

template <int N>
ArcMasterT<N>::ArcMasterT(const ExperimentConfig& cfg, double dt) : side_(cfg, dt), theta_good_(side_.theta_m_hat()) {}

template <int N>
typename ArcMasterT<N>::JVec ArcMasterT<N>::step(const ArmState& ms, const BackwardSample* rx, TickChecks& c,
                                                 TelemetryRecord& rec) {
  const auto mo = side_.step(ms, rx ? &rx->theta_ext : nullptr);
  set_column(rec.q_d, mo.q_d);
  set_column(rec.e_pm, mo.e_pm);
  copy_to(rec.theta_ext_rx, mo.theta_ext_used);
  set_column(rec.tau_fb, mo.tau_env_hat);  // the operator feels the rebuilt environment (digest 5)
  set_column(rec.theta_m_hat, side_.theta_m_hat());
  // What the step computed, in the simulator's divergence order, before anything is written.
  if (c.bad("q_d", mo.q_d) || c.bad("qdot_d", mo.qdot_d) || c.bad("tau_m", mo.tau_m) ||
      c.bad("theta_m_hat", side_.theta_m_hat()))
    return JVec::Zero(ms.q.size());
  theta_good_ = side_.theta_m_hat();
  return mo.tau_actuator;  // -tau_m (2.15)
}

template <int N>
void ArcMasterT<N>::fill(const ArmState&, ForwardSample&) const {}  // q_m only, set by the core

template <int N>
typename ArcMasterT<N>::JVec ArcMasterT<N>::gravity_hat(const JVec& q) const {
  return gravity_of_estimate(side_.model(), q, theta_good_);
}

template <int N>
void ArcMasterT<N>::record_frozen(const ArmState& ms, TelemetryRecord& rec) const {
  copy_to(rec.q_d, side_.target().q_d);  // the target is frozen where it was
  copy_to(rec.e_pm, ms.q - JointVec(side_.target().q_d));
  copy_to(rec.theta_m_hat, side_.theta_m_hat());
}

template <int N>
ArcSlaveT<N>::ArcSlaveT(const ExperimentConfig& cfg, double dt) : side_(cfg, dt), theta_good_(side_.theta_s_hat()) {}

template <int N>
typename ArcSlaveT<N>::JVec ArcSlaveT<N>::step(const ArmState& ss, const ForwardSample* rx, TickChecks& c,
                                               TelemetryRecord& rec) {
  const auto so = side_.step(ss, rx ? &rx->q : nullptr);
  set_column(rec.tau_ext_hat, so.tau_ext_hat);
  copy_to(rec.theta_ext_hat, side_.theta_ext_hat());
  set_column(rec.theta_s_hat, side_.theta_s_hat());
  if (c.bad("tau_s", so.tau_s) || c.bad("theta_s_hat", side_.theta_s_hat()) ||
      c.bad("theta_ext_hat", side_.theta_ext_hat()) || c.bad("v", side_.filter_v()) ||
      c.bad_gain("Gamma", side_.estimator().Gamma(), 2.0 * side_.estimator().beta_max()))  // 3.43, guard overshoot
    return JVec::Zero(ss.q.size());
  theta_good_ = side_.theta_s_hat();
  return so.tau_s;  // (3.28)
}

template <int N>
void ArcSlaveT<N>::hold_step(const ArmState& ss, const JVec& q_hold, TelemetryRecord& rec) {
  side_.hold_step(ss, q_hold);  // adaptation and estimator frozen
  copy_to(rec.tau_ext_hat, side_.estimator().torque_estimate(ss.q, ss.qdot));
  copy_to(rec.theta_ext_hat, side_.theta_ext_hat());
  copy_to(rec.theta_s_hat, side_.theta_s_hat());
}

template <int N>
void ArcSlaveT<N>::fill(const ArmState&, BackwardSample& out) const {
  out.theta_ext = side_.theta_ext_hat();
}

template <int N>
typename ArcSlaveT<N>::JVec ArcSlaveT<N>::gravity_hat(const JVec& q) const {
  return gravity_of_estimate(side_.model(), q, theta_good_);
}

template class ArcMasterT<kTwoLinkN>;
template class ArcMasterT<kDynamicJoints>;
template class ArcSlaveT<kTwoLinkN>;
template class ArcSlaveT<kDynamicJoints>;

}  // namespace teleop
