// Time-domain passivity approach on the delayed two-port (tdpa_controller.hpp, docs/controllers/tdpa.md).
#include "teleop/system/tdpa_controller.hpp"

#include "teleop/util/array_eigen.hpp"

namespace teleop {
namespace {

PassivityControllerParams series_params(const TdpaConfig& c, double dt) {
  PassivityControllerParams p;
  p.alpha_max = to_joint_vec(c.alpha_max);
  p.enabled = c.passivity_controller;
  p.dt = dt;
  return p;
}

// Gain of the drift term: the PD's own corner frequency K_p / K_d (0 where K_d = 0: no drift term).
JointVec drift_gain(const TdpaConfig& c) {
  const int n = static_cast<int>(c.kp.size());
  JointVec g(n);
  for (int j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    g(j) = c.kd[i] > 0.0 ? c.kp[i] / c.kd[i] : 0.0;
  }
  return g;
}

}  // namespace

TdpaMaster::TdpaMaster(const ExperimentConfig& cfg, double dt)
    : gravity_(cfg.arm, cfg.controller.tdpa.gravity_compensation), damping_(to_joint_vec(cfg.controller.tdpa.master_damping)),
      pc_(series_params(cfg.controller.tdpa, dt)),
      energy_(experiment_joints(cfg)),
      epoch_(experiment_joints(cfg)),
      e_prev_(JVec::Zero(damping_.size())),
      q_prev_(JVec::Zero(damping_.size())),
      observed_(JVec::Zero(damping_.size())),
      alpha_(JVec::Zero(damping_.size())) {}

TdpaMaster::JVec TdpaMaster::step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks,
                                  TelemetryRecord& rec) {
  if (connected_) energy_.add_work(e_prev_, arm.q - q_prev_);  // the held F_m's exact work over the period
  connected_ = false;
  q_prev_ = arm.q;
  const JVec f_rx = rx ? rx->effort : JVec::Zero(arm.q.size());    // F_s(t - T2)
  const JVec e_s_in = rx ? rx->energy : JVec::Zero(arm.q.size());  // E_s^in(t - T2)
  if (checks.bad("F_s_rx", f_rx) || checks.bad("E_s_in_rx", e_s_in)) return JVec::Zero(arm.q.size());
  observed_ = epoch_.observe(e_s_in, energy_.out());  // W_m (TDPN), within the epoch
  const auto r = pc_.apply(f_rx, arm.qdot, observed_);  // F_m = F_s + alpha_m qdot_m
  alpha_ = r.alpha;
  saturated_ += static_cast<std::uint64_t>(r.saturated);
  // M qddot + C qdot + G = tau_hum - tau_m (2.15); the local damper stands for the operator's hand
  // (a passive element at the operator port, outside the observed channel).
  const JVec tau_m = r.effort + damping_.cwiseProduct(arm.qdot) - gravity_(arm.q);
  if (checks.bad("tau_fb", r.effort) || checks.bad("tau_m", tau_m)) return JVec::Zero(arm.q.size());
  e_prev_ = r.effort;
  connected_ = true;
  copy_to(rec.tau_fb, r.effort);  // the operator feels F_m
  return -tau_m;  // the actuator applies -tau_m (2.15)
}

void TdpaMaster::fill(const ArmState& arm, ForwardSample& out) const {
  out.qdot = arm.qdot;
  out.energy = energy_.in();
}

TdpaSlave::TdpaSlave(const ExperimentConfig& cfg, double dt)
    : kp_(to_joint_vec(cfg.controller.tdpa.kp)),
      kd_(to_joint_vec(cfg.controller.tdpa.kd)),
      drift_(drift_gain(cfg.controller.tdpa)),
      gravity_(cfg.arm, cfg.controller.tdpa.gravity_compensation),
      pc_(cfg.controller.tdpa.passivity_controller, dt),
      energy_(static_cast<int>(kp_.size())),
      epoch_(static_cast<int>(kp_.size())),
      q_r_(JVec::Zero(kp_.size())),
      f_s_(JVec::Zero(kp_.size())),
      observed_(JVec::Zero(kp_.size())),
      lambda_(JVec::Ones(kp_.size())),
      dt_(dt) {}

TdpaSlave::JVec TdpaSlave::step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks,
                                TelemetryRecord& /*rec*/) {
  if (!started_) q_r_ = arm.q;
  started_ = true;
  JVec v_d = JVec::Zero(arm.q.size()), e_m_in = JVec::Zero(arm.q.size());
  if (rx) {
    v_d = rx->qdot + drift_.cwiseProduct(rx->q - q_r_);  // qdot_m(t - T1) and the drift term
    e_m_in = rx->energy;                                // E_m^in(t - T1)
  }
  if (checks.bad("v_d", v_d) || checks.bad("E_m_in_rx", e_m_in)) {
    f_s_.setZero();
    return JVec::Zero(arm.q.size());
  }
  observed_ = epoch_.observe(e_m_in, energy_.out());  // W_s (TDPN), within the epoch
  const JVec f0 = kp_.cwiseProduct(q_r_ - arm.q) - kd_.cwiseProduct(arm.qdot);  // F_s = f0 + K_d v_r
  const auto r = pc_.apply(f0, kd_, v_d, observed_);                             // v_r = lambda v_d
  lambda_ = r.lambda;
  f_s_ = f0 + kd_.cwiseProduct(r.velocity);  // PD coupling on q_r
  const JVec tau_s = f_s_ + gravity_(arm.q);  // M qddot + C qdot + G = tau_s - tau_ext (2.16)
  if (checks.bad("F_s", f_s_) || checks.bad("tau_s", tau_s)) {
    f_s_.setZero();
    return JVec::Zero(arm.q.size());
  }
  const JVec dq_r = r.velocity * dt_;
  energy_.add_work(-f_s_, dq_r);  // the channel's slave end: power in = -F_s v_r, exact over the period
  q_r_ += dq_r;
  return tau_s;
}

void TdpaSlave::hold_step(const ArmState& /*arm*/, const JVec& q_hold, TelemetryRecord& /*rec*/) {
  q_r_ = q_hold;
  started_ = true;
  f_s_.setZero();
}

void TdpaSlave::fill(const ArmState& arm, BackwardSample& out) const {
  out.effort = f_s_;
  out.energy = energy_.in();
  out.q = arm.q;
  out.qdot = arm.qdot;
}

}  // namespace teleop
