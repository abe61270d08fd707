#include "teleop/system/master_side.hpp"

#include <cmath>

#include "teleop/util/array_eigen.hpp"

namespace teleop {

AdaptiveRobustLaw::Gains make_law_gains(const ArmControllerConfig& c) {
  AdaptiveRobustLaw::Gains g;
  g.K2 = to_joint_vec(c.K2);
  g.Kd = to_joint_vec(c.Kd);
  g.gamma = to_param_vec(c.gamma);
  g.boundary_layer = c.boundary_layer;
  g.sign = c.adaptive_law;
  g.order = c.update_order;
  if (c.projection.enabled) g.projection = ArmParamBox{to_param_vec(c.projection.min), to_param_vec(c.projection.max)};
  return g;
}

ParamVec initial_theta_hat(const ArmControllerConfig& c, const ArmConfig& arm) {
  return c.theta_hat0_set ? to_param_vec(c.theta_hat0) : arm_base_theta(arm);  // theta_b (= theta for two_link)
}

template <int N>
MasterSideT<N>::MasterSideT(const ExperimentConfig& cfg, double dt)
    : dt_(dt),
      model_(arm_model(cfg.arm)),
      K1_(to_joint_vec(cfg.master.K1)),
      theta_ext0_(cfg.estimator.theta0[0], cfg.estimator.theta0[1], cfg.estimator.theta0[2]),
      target_(model_, cfg.target.theta_set ? to_param_vec(cfg.target.theta) : arm_theta(cfg.arm),
              typename Target::State{to_joint_vec(cfg.master.q0), to_joint_vec(cfg.master.qdot0)}),
      law_(model_, make_law_gains(cfg.master), initial_theta_hat(cfg.master, cfg.arm)),
      env_fade_(static_cast<std::uint64_t>(std::llround(cfg.safety.ramp_s / dt))),
      blend_(static_cast<std::uint64_t>(std::llround(cfg.safety.ramp_s / dt))),
      last_used_(theta_ext0_),
      blend_from_(theta_ext0_) {}

template <int N>
typename MasterSideT<N>::Output MasterSideT<N>::step(const JVec& q, const JVec& qdot, const JVec& tau_hum,
                                                     const EnvVec* theta_ext_rx) {
  Output o;
  o.theta_ext_used = theta_ext_rx ? *theta_ext_rx : theta_ext0_;
  if (blend_.active()) {  // a restarted slave's estimate (blend_estimate)
    const double s = blend_.advance();
    if (s < 1.0) o.theta_ext_used = blend_from_ + s * (o.theta_ext_used - blend_from_);
  }
  last_used_ = o.theta_ext_used;
  if (env_fade_.active()) o.theta_ext_used *= env_fade_.advance();  // a --join's fade-in (start_from)
  const auto& s = target_.state();
  o.q_d = s.q_d;
  o.qdot_d = s.qdot_d;
  o.qddot_d = target_.acceleration(s, tau_hum, o.theta_ext_used);
  o.tau_env_hat = Target::env_torque(s, o.theta_ext_used);
  o.e_pm = q - o.q_d;                                             // (3.2)
  const JVec e_pm_dot = qdot - o.qdot_d;                          // (3.3)
  const JVec qdot_mo = o.qdot_d - K1_.cwiseProduct(o.e_pm);       // (3.4)
  const JVec qddot_mo = o.qddot_d - K1_.cwiseProduct(e_pm_dot);   // (3.5)
  const auto r = law_.step(q, qdot, qdot_mo, qddot_mo, dt_);
  o.delta_m = r.delta;
  o.tau_m = r.u + tau_hum;   // (3.12): Y theta_hat + tau_hum + K_m2 delta + K_dm sgn(delta)
  o.tau_actuator = -o.tau_m;  // (2.15)
  target_.advance(dt_, tau_hum, o.theta_ext_used, o.qddot_d);  // RK4's k1 is this step's qddot_d
  return o;
}

template class MasterSideT<kTwoLinkN>;
template class MasterSideT<kDynamicJoints>;

}  // namespace teleop
