#include "teleop/system/slave_side.hpp"

#include "teleop/util/array_eigen.hpp"

#include "teleop/system/master_side.hpp"

namespace teleop {

EstimatorParams estimator_params(const EstimatorConfig& c) {
  EstimatorParams p;
  p.nu = c.nu;
  p.alpha = c.alpha;
  p.beta_max = c.beta_max;
  p.gamma0 = c.gamma0;
  p.theta0 = EnvVec(c.theta0[0], c.theta0[1], c.theta0[2]);
  p.min = EnvVec(c.min[0], c.min[1], c.min[2]);
  p.max = EnvVec(c.max[0], c.max[1], c.max[2]);
  p.sign = c.sign;
  return p;
}

template <int N>
SlaveSideT<N>::SlaveSideT(const ExperimentConfig& cfg, double dt)
    : dt_(dt),
      model_(arm_model(cfg.arm)),
      K1_(to_joint_vec(cfg.slave.K1)),
      q_m0_(to_joint_vec(cfg.master.q0)),
      filter_(cfg.slave.Z_r, dt, q_m0_),
      estimator_(estimator_params(cfg.estimator)),
      law_(model_, make_law_gains(cfg.slave), initial_theta_hat(cfg.slave, cfg.arm)),
      source_(cfg.estimator.source),
      observer_(model_, arm_theta(cfg.arm), cfg.estimator.observer_gain),
      last_tau_s_(JVec::Zero(model_.joints())) {}

template <int N>
typename SlaveSideT<N>::Output SlaveSideT<N>::step(const JVec& q, const JVec& qdot, const JVec& tau_ext,
                                                   const JMask& in_contact, const JVec* q_m_rx) {
  Output o;
  o.q_m_rx = q_m_rx ? *q_m_rx : q_m0_;
  o.v = filter_.v();
  o.a = filter_.a(o.q_m_rx);
  o.e_ps = q - o.q_m_rx;                                     // (3.21), raw received sample
  const JVec e_ps_dot = qdot - o.v;
  const JVec qdot_so = o.v - K1_.cwiseProduct(o.e_ps);       // (3.22)
  const JVec qddot_so = o.a - K1_.cwiseProduct(e_ps_dot);
  // Estimate first (3.38 - 3.44), then the torque with the new estimate.
  // The measurement: the plant's sensor (as in the thesis's simulation), or the momentum observer
  // driven by the torque applied over the last period (no force sensor; contact not known).
  const bool sensor = source_ == MeasurementSource::kSensor;
  if (!sensor) observer_.update(dt_, q, qdot, last_tau_s_);
  o.tau_ext_meas = sensor ? tau_ext : observer_.tau_ext();
  estimator_.update(dt_, q, qdot, o.tau_ext_meas, sensor ? in_contact : JMask(JMask::Constant(q.size(), true)));
  o.tau_ext_hat = estimator_.torque_estimate(q, qdot);  // (3.41)
  const auto r = law_.step(q, qdot, qdot_so, qddot_so, dt_);
  o.delta_s = r.delta;
  o.tau_s = -r.u + o.tau_ext_hat;  // (3.28)
  last_tau_s_ = o.tau_s;
  filter_.advance(o.q_m_rx);
  return o;
}

template <int N>
void SlaveSideT<N>::hold_step(const ArmState& s, const JointVec& q_ref) {
  if (source_ != MeasurementSource::kSensor) observer_.update(dt_, to_n<N>(s.q), to_n<N>(s.qdot), last_tau_s_);
  filter_.advance(to_n<N>(q_ref));
}

template class SlaveSideT<kTwoLinkN>;
template class SlaveSideT<kDynamicJoints>;

}  // namespace teleop
