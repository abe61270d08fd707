#pragma once
// Spring-damper environment in contact with the slave (2.7, 4.2): tau_ext_j = B qdot_j + K q_j + C,
// optionally only where q_j >= q_contact_j (no interaction away from the foam).
#include "teleop/plant/plant_params.hpp"
#include "teleop/types.hpp"

namespace teleop {

class Environment {
 public:
  using JVec = JointVec;
  using JMask = JointMask;
  explicit Environment(const EnvironmentConfig& cfg) : cfg_(cfg) {}

  JMask in_contact(const JVec& q) const {
    JMask m(q.size());
    in_contact_into(q, m);
    return m;
  }
  /// The same into m (q's size).
  void in_contact_into(const JVec& q, JMask& m) const {
    m.resize(q.size());
    for (int j = 0; j < q.size(); ++j) m(j) = !cfg_.contact_enabled || q(j) >= cfg_.q_contact[j];
  }
  /// tau_ext (4.2): the torque the environment exerts against the slave.
  /// Any joint-vector type (JointVec, or Vec<2> in the two-link arm's RK4); the result has q's type.
  template <class V>
  V torque(const V& q, const V& qdot) const {
    V tau(q.size());
    torque_into(q, qdot, tau);
    return tau;
  }
  /// The same into tau (q's size).
  template <class V>
  void torque_into(const V& q, const V& qdot, V& tau) const {
    for (int j = 0; j < q.size(); ++j) {
      const bool c = !cfg_.contact_enabled || q(j) >= cfg_.q_contact[j];
      tau(j) = c ? cfg_.B * qdot(j) + cfg_.K * q(j) + cfg_.C : 0.0;
    }
  }
  EnvVec theta() const { return EnvVec(cfg_.B, cfg_.K, cfg_.C); }

 private:
  EnvironmentConfig cfg_;
};

}  // namespace teleop
