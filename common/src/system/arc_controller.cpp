#include "teleop/system/arc_controller.hpp"

#include <limits>

#include "teleop/util/array_eigen.hpp"

namespace teleop {

JointVec gravity_of_estimate(const ArmModel& model, const JointVec& q, const ParamVec& theta) {
  if (!theta.allFinite()) return JointVec::Constant(model.joints(), std::numeric_limits<double>::quiet_NaN());
  ArmData data(model);  // on a hold only: a workspace of its own keeps the controllers' const
  return base_gravity(model, data, q, theta);  // theta: the base parameters the laws adapt
}

ArcMaster::ArcMaster(const ExperimentConfig& cfg, double dt) : side_(cfg, dt), theta_good_(side_.theta_m_hat()) {}

ArcMaster::JVec ArcMaster::step(const ArmState& ms, const BackwardSample* rx, TickChecks& c, TelemetryRecord& rec) {
  const auto mo = side_.step(ms, rx ? &rx->theta_ext : nullptr);
  copy_to(rec.q_d, mo.q_d);
  copy_to(rec.e_pm, mo.e_pm);
  copy_to(rec.theta_ext_rx, mo.theta_ext_used);
  copy_to(rec.tau_fb, mo.tau_env_hat);  // the operator feels the rebuilt environment (digest 5)
  copy_to(rec.theta_m_hat, side_.theta_m_hat());
  // What the step computed, in the simulator's divergence order, before anything is written.
  if (c.bad("q_d", mo.q_d) || c.bad("qdot_d", mo.qdot_d) || c.bad("tau_m", mo.tau_m) ||
      c.bad("theta_m_hat", side_.theta_m_hat()))
    return JVec::Zero(ms.q.size());
  theta_good_ = side_.theta_m_hat();
  return mo.tau_actuator;  // -tau_m (2.15)
}

void ArcMaster::fill(const ArmState&, ForwardSample&) const {}  // q_m only, set by the core

ArcMaster::JVec ArcMaster::gravity_hat(const JVec& q) const { return gravity_of_estimate(side_.model(), q, theta_good_); }

void ArcMaster::record_frozen(const ArmState& ms, TelemetryRecord& rec) const {
  copy_to(rec.q_d, side_.target().q_d);  // the target is frozen where it was
  copy_to(rec.e_pm, ms.q - side_.target().q_d);
  copy_to(rec.theta_m_hat, side_.theta_m_hat());
}

ArcSlave::ArcSlave(const ExperimentConfig& cfg, double dt) : side_(cfg, dt), theta_good_(side_.theta_s_hat()) {}

ArcSlave::JVec ArcSlave::step(const ArmState& ss, const ForwardSample* rx, TickChecks& c, TelemetryRecord& rec) {
  const auto so = side_.step(ss, rx ? &rx->q : nullptr);
  copy_to(rec.tau_ext_hat, so.tau_ext_hat);
  copy_to(rec.theta_ext_hat, side_.theta_ext_hat());
  copy_to(rec.theta_s_hat, side_.theta_s_hat());
  if (c.bad("tau_s", so.tau_s) || c.bad("theta_s_hat", side_.theta_s_hat()) ||
      c.bad("theta_ext_hat", side_.theta_ext_hat()) || c.bad("v", side_.filter_v()))
    return JVec::Zero(ss.q.size());
  theta_good_ = side_.theta_s_hat();
  return so.tau_s;  // (3.28)
}

void ArcSlave::hold_step(const ArmState& ss, const JVec& q_hold, TelemetryRecord& rec) {
  side_.hold_step(ss, q_hold);  // adaptation and estimator frozen
  copy_to(rec.tau_ext_hat, side_.estimator().torque_estimate(ss.q, ss.qdot));
  copy_to(rec.theta_ext_hat, side_.theta_ext_hat());
  copy_to(rec.theta_s_hat, side_.theta_s_hat());
}

void ArcSlave::fill(const ArmState&, BackwardSample& out) const { out.theta_ext = side_.theta_ext_hat(); }

ArcSlave::JVec ArcSlave::gravity_hat(const JVec& q) const { return gravity_of_estimate(side_.model(), q, theta_good_); }

}  // namespace teleop
