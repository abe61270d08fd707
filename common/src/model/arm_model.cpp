#include "teleop/model/arm_model.hpp"

#include "teleop/model/two_link_terms.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace teleop {

ArmModel ArmModel::two_link(double g, CoriolisForm form) {
  ArmModel m(ArmModelKind::kTwoLink, 2, 5, g, form);
  m.compute_base();
  return m;
}

ArmModel ArmModel::linear(int n) {
  if (n < 1 || n > kMaxJoints)
    throw std::invalid_argument("ArmModel::linear: n must be in [1, " + std::to_string(kMaxJoints) + "] (got " +
                                std::to_string(n) + ")");
  ArmModel m(ArmModelKind::kLinear, n, 2 * n, 0.0, CoriolisForm::kChristoffel);
  m.compute_base();
  return m;
}

ArmModel ArmModel::chain(SerialChain chain) {
  if (chain.n < 1 || chain.n > kMaxJoints || chain.pi.size() != chain.params())
    throw std::invalid_argument("ArmModel::chain: '" + chain.name + "' has n = " + std::to_string(chain.n) +
                                " and " + std::to_string(chain.pi.size()) + " parameters (want 1..16 joints, 10 per link)");
  ArmModel m(ArmModelKind::kChain, chain.n, chain.params(), chain.gravity.norm(), CoriolisForm::kChristoffel);
  m.chain_ = std::make_shared<const SerialChain>(std::move(chain));
  m.compute_base();
  return m;
}

void ArmModel::compute_base() {
  if (kind_ == ArmModelKind::kChain) {
    base_ = std::make_shared<const BaseParameters>(chain_base_parameters(*chain_));
    return;
  }
  // Closed forms: q in [-pi, pi] per joint (both are 2 pi periodic in q).
  const ArmModel self = *this;
  ArmData d(self);
  const RegressorFn fn = [&](const JointVec& q, const JointVec& qd, const JointVec& v, const JointVec& a,
                             RegressorMat& Y) { Y = regressor(self, d, q, qd, v, a); };
  base_ = std::make_shared<const BaseParameters>(
      compute_base_parameters(n_, p_, JointVec::Constant(n_, -M_PI), JointVec::Constant(n_, M_PI), fn));
}

ParamVec ArmModel::two_link_theta(double m1, double m2, double l1, double l2) {
  ParamVec th(5);
  th << l2 * l2 * m2 + l1 * l1 * (m1 + m2), l1 * l2 * m2, l2 * l2 * m2, l2 * m2, l1 * (m1 + m2);
  return th;
}

ParamVec ArmModel::linear_theta(const JointVec& J, const JointVec& B) {
  ParamVec th(J.size() + B.size());
  th << J, B;
  return th;
}

ArmData::ArmData(const ArmModel& m)
    : M(JointMat::Zero(m.joints(), m.joints())),
      C(JointMat::Zero(m.joints(), m.joints())),
      G(JointVec::Zero(m.joints())),
      damping(JointVec::Zero(m.joints())),
      qddot(JointVec::Zero(m.joints())),
      zero_n(JointVec::Zero(m.joints())),
      Y(RegressorMat::Zero(m.joints(), m.params())),
      Y_b(RegressorMat::Zero(m.joints(), m.params())) {
  if (m.serial_chain()) chain.emplace(*m.serial_chain());
}

const JointMat& inertia(const ArmModel& m, ArmData& d, const JointVec& q, const ParamVec& th) {
  if (m.kind() == ArmModelKind::kChain) return chain_inertia(*m.serial_chain(), *d.chain, q, th);
  if (m.kind() == ArmModelKind::kLinear) {
    d.M.setZero();
    d.M.diagonal() = th.head(m.joints());
    return d.M;
  }
  two_link::inertia(q, th, d.M);  // M (4.1)
  return d.M;
}

const JointMat& coriolis(const ArmModel& m, ArmData& d, const JointVec& q, const JointVec& qdot, const ParamVec& th) {
  if (m.kind() == ArmModelKind::kChain) return chain_coriolis(*m.serial_chain(), *d.chain, q, qdot, th);
  if (m.kind() == ArmModelKind::kLinear) {
    d.C.setZero();  // no coupling between the joints
    return d.C;
  }
  two_link::coriolis(q, qdot, th, m.coriolis_form(), d.C);  // digest C2
  return d.C;
}

const JointVec& gravity(const ArmModel& m, ArmData& d, const JointVec& q, const ParamVec& th) {
  if (m.kind() == ArmModelKind::kChain) return chain_gravity(*m.serial_chain(), *d.chain, q, th);
  if (m.kind() == ArmModelKind::kLinear) {
    d.G.setZero();
    return d.G;
  }
  two_link::gravity(q, th, m.g(), d.G);  // (4.1), digest C1
  return d.G;
}

const JointVec& damping(const ArmModel& m, ArmData& d, const JointVec& v, const ParamVec& th) {
  if (m.kind() == ArmModelKind::kLinear) {
    d.damping = th.tail(m.joints()).cwiseProduct(v);  // B qdot (6.8)
  } else {
    d.damping.setZero();  // two_link, chain: no joint friction modelled
  }
  return d.damping;
}

const JointVec& forward_dynamics(const ArmModel& m, ArmData& d, const JointVec& q, const JointVec& qdot,
                                 const JointVec& tau, const ParamVec& th, bool with_gravity) {
  switch (m.kind()) {
    case ArmModelKind::kTwoLink: two_link::forward(q, qdot, tau, th, m.g(), with_gravity, d.qddot); break;
    case ArmModelKind::kLinear: {
      const int n = m.joints();  // (6.8): qddot_j = (tau_j - B_j qdot_j) / J_j
      for (int j = 0; j < n; ++j) d.qddot(j) = (tau(j) - th(n + j) * qdot(j)) / th(j);
      break;
    }
    case ArmModelKind::kChain:
      return chain_forward_dynamics(*m.serial_chain(), *d.chain, q, qdot, tau, th, with_gravity);
  }
  return d.qddot;
}

const RegressorMat& regressor(const ArmModel& m, ArmData& d, const JointVec& q, const JointVec& qdot,
                              const JointVec& v, const JointVec& a) {
  if (m.kind() == ArmModelKind::kChain) return chain_regressor(*m.serial_chain(), *d.chain, q, qdot, v, a);
  if (m.kind() == ArmModelKind::kLinear) {
    const int n = m.joints();
    d.Y.setZero();
    for (int j = 0; j < n; ++j) {
      d.Y(j, j) = a(j);      // J_j qddot_o_j
      d.Y(j, n + j) = v(j);  // B_j qdot_o_j
    }
    return d.Y;
  }
  two_link::regressor(q, qdot, v, a, m.g(), m.coriolis_form(), d.Y);  // (4.1, 4.3)
  return d.Y;
}

const RegressorMat& base_regressor(const ArmModel& m, ArmData& d, const JointVec& q, const JointVec& qdot,
                                   const JointVec& v, const JointVec& a) {
  if (m.base_is_full()) return regressor(m, d, q, qdot, v, a);  // Y_b = Y: no column copy
  m.base().select(regressor(m, d, q, qdot, v, a), d.Y_b);
  return d.Y_b;
}

const JointVec& base_gravity(const ArmModel& m, ArmData& d, const JointVec& q, const ParamVec& th_b) {
  if (m.base_is_full()) return gravity(m, d, q, th_b);  // theta_b = theta: the closed form, exactly
  d.zero_n.setZero(m.joints());
  d.G.noalias() = base_regressor(m, d, q, d.zero_n, d.zero_n, d.zero_n).lazyProduct(th_b);  // Y_b(q, 0, 0, 0) theta_b
  return d.G;
}

}  // namespace teleop
