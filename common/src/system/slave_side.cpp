#include "teleop/system/slave_side.hpp"

#include "teleop/util/array_eigen.hpp"

#include "teleop/system/master_side.hpp"

namespace teleop {

SlaveSide::SlaveSide(const ExperimentConfig& cfg, double dt)
    : dt_(dt),
      model_(cfg.arm.g, cfg.arm.coriolis),
      K1_(to_vec(cfg.slave.K1)),
      q_m0_(to_vec(cfg.master.q0)),
      filter_(cfg.slave.Z_r, dt, q_m0_),
      estimator_(cfg.estimator),
      law_(model_, make_law_gains(cfg.slave), initial_theta_hat(cfg.slave, cfg.arm)),
      source_(cfg.estimator.source),
      observer_(cfg.arm.g, TwoLinkArm::theta_from(cfg.arm), cfg.estimator.observer_gain) {}

SlaveSide::Output SlaveSide::step(const ArmState& s, const JVec* q_m_rx) {
  Output o;
  o.q_m_rx = q_m_rx ? *q_m_rx : q_m0_;
  o.v = filter_.v();
  o.a = filter_.a(o.q_m_rx);
  o.e_ps = s.q - o.q_m_rx;                                   // (3.21), raw received sample
  const JVec e_ps_dot = s.qdot - o.v;
  const JVec qdot_so = o.v - K1_.cwiseProduct(o.e_ps);       // (3.22)
  const JVec qddot_so = o.a - K1_.cwiseProduct(e_ps_dot);
  // Estimate first (3.38 - 3.44), then the torque with the new estimate.
  // The measurement: the plant's sensor (as in the thesis's simulation), or the momentum observer
  // driven by the torque applied over the last period (no force sensor; contact not known).
  observer_.update(dt_, s.q, s.qdot, last_tau_s_);
  const bool sensor = source_ == MeasurementSource::kSensor;
  o.tau_ext_meas = sensor ? s.tau_interaction : observer_.tau_ext();
  estimator_.update(dt_, s.q, s.qdot, o.tau_ext_meas,
                    sensor ? s.in_contact : Eigen::Matrix<bool, kArmJoints, 1>::Constant(true));
  o.tau_ext_hat = estimator_.torque_estimate(s.q, s.qdot);  // (3.41)
  const auto r = law_.step(s.q, s.qdot, qdot_so, qddot_so, dt_);
  o.delta_s = r.delta;
  o.tau_s = -r.u + o.tau_ext_hat;  // (3.28)
  last_tau_s_ = o.tau_s;
  filter_.advance(o.q_m_rx);
  return o;
}

void SlaveSide::hold_step(const ArmState& s, const JVec& q_ref) {
  observer_.update(dt_, s.q, s.qdot, last_tau_s_);
  filter_.advance(q_ref);
}

}  // namespace teleop
