#include "teleop/system/wave_controller.hpp"

#include "teleop/util/array_eigen.hpp"

namespace teleop {

namespace {
void no_arc_columns(TelemetryRecord& rec) {  // the wave scheme has no target, estimates or theta_ext
  rec.tau_fb.setConstant(TelemetryRecord::kNaN);  // until F_m passed the checks
  rec.q_d.setConstant(TelemetryRecord::kNaN);
  rec.e_pm.setConstant(TelemetryRecord::kNaN);
  rec.theta_ext_rx.fill(TelemetryRecord::kNaN);
  rec.theta_m_hat.fill(TelemetryRecord::kNaN);
}
void no_slave_estimates(TelemetryRecord& rec) {
  rec.tau_ext_hat.setConstant(TelemetryRecord::kNaN);
  rec.theta_ext_hat.fill(TelemetryRecord::kNaN);
  rec.theta_s_hat.fill(TelemetryRecord::kNaN);
}
}  // namespace

WaveMaster::WaveMaster(const ExperimentConfig& cfg, double /*dt*/)
    : port_(to_joint_vec(cfg.controller.wave.b)), gravity_(cfg.arm, cfg.controller.wave.gravity_compensation) {
  const int n = experiment_joints(cfg);
  out_ = {JVec::Zero(n), JVec::Zero(n)};
  qdot_ = JVec::Zero(n);
}

WaveMaster::JVec WaveMaster::step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks,
                                  TelemetryRecord& rec) {
  no_arc_columns(rec);
  stepped_ = true;
  const JVec v_m = rx ? rx->w : JVec::Zero(arm.q.size());  // v_m(t) = v_s(t - T2) (6.5); none yet: nothing returned
  out_ = {JVec::Zero(arm.q.size()), JVec::Zero(arm.q.size())};
  if (checks.bad("v_m", v_m)) return JVec::Zero(arm.q.size());
  const auto o = port_.step(arm.qdot, v_m);  // (6.4)
  const JVec tau = -o.F + gravity_(arm.q);   // the channel's force opposes the operator (2.15)
  if (checks.bad("F_m", o.F) || checks.bad("u_m", o.u) || checks.bad("tau_m", tau)) return JVec::Zero(arm.q.size());
  out_ = o;
  qdot_ = arm.qdot;
  copy_to(rec.tau_fb, o.F);  // the operator feels F_m
  return tau;
}

void WaveMaster::fill(const ArmState& /*arm*/, ForwardSample& out) const {
  out.w = stepped_ ? out_.u : JVec::Zero(qdot_.size());  // u_m (6.4)
  stepped_ = false;
}

WaveSlave::WaveSlave(const ExperimentConfig& cfg, double /*dt*/)
    : port_(to_joint_vec(cfg.controller.wave.b), to_joint_vec(cfg.controller.wave.slave_kv)),
      gravity_(cfg.arm, cfg.controller.wave.gravity_compensation) {
  const int n = experiment_joints(cfg);
  out_ = {JVec::Zero(n), JVec::Zero(n), JVec::Zero(n)};
}

WaveSlave::JVec WaveSlave::step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks,
                                TelemetryRecord& rec) {
  no_slave_estimates(rec);
  const JVec u_s = rx ? rx->w : JVec::Zero(arm.q.size());  // u_s(t) = u_m(t - T1) (6.5)
  out_ = {JVec::Zero(arm.q.size()), JVec::Zero(arm.q.size()), JVec::Zero(arm.q.size())};
  if (checks.bad("u_s", u_s)) return JVec::Zero(arm.q.size());
  const auto o = port_.step(u_s, arm.qdot);  // velocity command, local loop and v_s
  const JVec tau = o.F + gravity_(arm.q);
  if (checks.bad("qdot_sd", o.qdot_sd) || checks.bad("F_s", o.F) || checks.bad("v_s", o.v) ||
      checks.bad("tau_s", tau))
    return JVec::Zero(arm.q.size());
  out_ = o;
  return tau;
}

void WaveSlave::hold_step(const ArmState& /*arm*/, const JVec& q_hold, TelemetryRecord& rec) {
  no_slave_estimates(rec);
  out_ = {JVec::Zero(q_hold.size()), JVec::Zero(q_hold.size()), port_.matched_termination()};
}

void WaveSlave::fill(const ArmState& arm, BackwardSample& out) const {
  out.w = out_.v;  // v_s (6.2)
  if (arm.q.allFinite()) out.q = arm.q;  // q_s, measurement only (link_sample.hpp)
}

}  // namespace teleop
