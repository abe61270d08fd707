#include "teleop/system/hashemzadeh_controller.hpp"

#include "teleop/system/arc_controller.hpp"
#include "teleop/system/master_side.hpp"
#include "teleop/util/array_eigen.hpp"

namespace teleop {

namespace {
using JVec = JointVec;
using Law = HashemzadehLaw;

JVec finite_or(const JVec& v, const JVec& fallback) { return v.allFinite() ? v : fallback; }
}  // namespace

Law::Params hashemzadeh_params(const HashemzadehConfig& c, const ParamList& gamma) {
  Law::Params p;
  p.K = to_joint_vec(c.K);
  p.K_delta = to_joint_vec(c.K_delta);
  p.gamma = to_param_vec(gamma);
  p.boundary_layer = c.boundary_layer;
  p.eps_min = c.eps_min;
  return p;
}

Law::Errors hashemzadeh_errors(const ArmState& arm, const JVec& q_r, const JVec& qdot_r) {
  Law::Errors e;
  e.e_p = q_r - arm.q;           // (6.12)
  e.e_v = qdot_r - arm.qdot;     // (6.14)
  e.edot_p = e.e_v;              // d/dt q_r(t - T) ~ qdot_r(t - T): (1 - Tdot) taken as 1
  return e;
}

HashemzadehMaster::HashemzadehMaster(const ExperimentConfig& cfg, double dt)
    : dt_(dt),
      model_(arm_model(cfg.arm)),
      data_(model_),
      law_(model_, hashemzadeh_params(cfg.controller.hashemzadeh, cfg.controller.hashemzadeh.gamma_m),
           initial_theta_hat(cfg.master, cfg.arm)),  // theta_hat0 or the true theta (§5.2 mismatch)
      q_r0_(to_joint_vec(cfg.slave.q0)),
      qdot_r0_(to_joint_vec(cfg.slave.qdot0)),
      theta_nominal_(arm_theta(cfg.arm)),
      theta_good_(law_.theta_hat()),
      tau_fb_(JVec::Zero(model_.joints())),
      qdot_last_(to_joint_vec(cfg.master.qdot0)) {}

JVec HashemzadehMaster::step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks,
                             TelemetryRecord& rec) {
  const JVec q_r = rx ? rx->q : q_r0_, qdot_r = rx ? rx->qdot : qdot_r0_;  // q_s, qdot_s (t - T2)
  if (arm.qdot.allFinite()) qdot_last_ = arm.qdot;
  const auto e = hashemzadeh_errors(arm, q_r, qdot_r);
  const auto o = law_.step(arm.q, arm.qdot, e, dt_);
  const JVec tau_m = o.u;  // (6.11)
  tau_fb_ = tau_m + gravity(model_, data_, arm.q, theta_nominal_);  // what the hand feels
  copy_to(rec.q_d, q_r);
  copy_to(rec.e_pm, -e.e_p);  // q_m - q_s(t - T2)
  copy_to(rec.theta_m_hat, law_.theta_hat());
  copy_to(rec.tau_fb, tau_fb_);
  rec.theta_ext_rx = {TelemetryRecord::kNaN, TelemetryRecord::kNaN, TelemetryRecord::kNaN};
  // The received sample itself was checked by the core.
  if (checks.bad("eps_m", o.eps) || checks.bad("tau_m", tau_m) || checks.bad("theta_m_hat", law_.theta_hat()) ||
      checks.bad("tau_fb", tau_fb_))
    return JVec::Zero(arm.q.size());
  theta_good_ = law_.theta_hat();
  return -tau_m;  // (6.10): the master's actuator applies -tau_m
}

void HashemzadehMaster::fill(const ArmState& arm, ForwardSample& out) const {
  out.qdot = finite_or(arm.qdot, qdot_last_);  // out.q = q_m is set by the core (6.12)
}

JVec HashemzadehMaster::gravity_hat(const JVec& q) const { return gravity_of_estimate(model_, q, theta_good_); }

void HashemzadehMaster::start_from(const ArmState& arm) {
  q_r0_ = arm.q;
  qdot_r0_.setZero();
}

HashemzadehSlave::HashemzadehSlave(const ExperimentConfig& cfg, double dt)
    : dt_(dt),
      model_(arm_model(cfg.arm)),
      data_(model_),
      law_(model_, hashemzadeh_params(cfg.controller.hashemzadeh, cfg.controller.hashemzadeh.gamma_s),
           initial_theta_hat(cfg.slave, cfg.arm)),
      q_r0_(to_joint_vec(cfg.master.q0)),
      qdot_r0_(to_joint_vec(cfg.master.qdot0)),
      theta_good_(law_.theta_hat()),
      q_last_(to_joint_vec(cfg.slave.q0)),
      qdot_last_(to_joint_vec(cfg.slave.qdot0)) {}

void HashemzadehSlave::record(TelemetryRecord& rec) const {
  copy_to(rec.theta_s_hat, law_.theta_hat());
  rec.tau_ext_hat.setConstant(TelemetryRecord::kNaN);
  rec.theta_ext_hat = {TelemetryRecord::kNaN, TelemetryRecord::kNaN, TelemetryRecord::kNaN};
}

JVec HashemzadehSlave::step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks, TelemetryRecord& rec) {
  const JVec q_r = rx ? rx->q : q_r0_, qdot_r = rx ? rx->qdot : qdot_r0_;  // q_m, qdot_m (t - T1)
  if (arm.q.allFinite()) q_last_ = arm.q;
  if (arm.qdot.allFinite()) qdot_last_ = arm.qdot;
  const auto e = hashemzadeh_errors(arm, q_r, qdot_r);
  const auto o = law_.step(arm.q, arm.qdot, e, dt_);
  const JVec tau_s = -o.u;  // (6.11)
  record(rec);
  if (checks.bad("eps_s", o.eps) || checks.bad("tau_s", tau_s) || checks.bad("theta_s_hat", law_.theta_hat()))
    return JVec::Zero(arm.q.size());
  theta_good_ = law_.theta_hat();
  return tau_s;  // (6.10): the slave's actuator applies tau_s
}

void HashemzadehSlave::hold_step(const ArmState& arm, const JVec& /*q_hold*/, TelemetryRecord& rec) {
  if (arm.q.allFinite()) q_last_ = arm.q;
  if (arm.qdot.allFinite()) qdot_last_ = arm.qdot;
  record(rec);
}

void HashemzadehSlave::fill(const ArmState& arm, BackwardSample& out) const {
  out.q = finite_or(arm.q, q_last_);  // (6.12)
  out.qdot = finite_or(arm.qdot, qdot_last_);
}

JVec HashemzadehSlave::gravity_hat(const JVec& q) const { return gravity_of_estimate(model_, q, theta_good_); }

}  // namespace teleop
