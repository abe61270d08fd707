#include "teleop/model/two_link_arm.hpp"

#include <cmath>

namespace teleop {

TwoLinkArm::TwoLinkArm(double g, CoriolisForm form) : g_(g), form_(form) {}

TwoLinkArm::PVec TwoLinkArm::theta_from(double m1, double m2, double l1, double l2) {
  PVec th;
  th << l2 * l2 * m2 + l1 * l1 * (m1 + m2), l1 * l2 * m2, l2 * l2 * m2, l2 * m2, l1 * (m1 + m2);
  return th;
}

TwoLinkArm::JMat TwoLinkArm::inertia(const JVec& q, const PVec& th) const {
  const double c2 = std::cos(q(1));
  JMat M;
  M << th(0) + 2.0 * th(1) * c2, th(2) + th(1) * c2,  //
      th(2) + th(1) * c2, th(2);
  return M;
}

TwoLinkArm::JMat TwoLinkArm::coriolis(const JVec& q, const JVec& qdot, const PVec& th) const {
  const double h = th(1) * std::sin(q(1));
  JMat C;
  if (form_ == CoriolisForm::kChristoffel) {  // digest C2: Mdot - 2C skew-symmetric
    C << -h * qdot(1), -h * (qdot(0) + qdot(1)),  //
        h * qdot(0), 0.0;
  } else {  // printed form of 4.1: same C qdot, not skew-symmetric
    C << -2.0 * h * qdot(1), -h * qdot(1),  //
        h * qdot(0), 0.0;
  }
  return C;
}

TwoLinkArm::JVec TwoLinkArm::gravity(const JVec& q, const PVec& th) const {
  const double c12 = std::cos(q(0) + q(1));
  JVec G;
  G << g_ * (th(3) * c12 + th(4) * std::cos(q(0))), g_ * th(3) * c12;  // digest C1: g on both terms
  return G;
}

TwoLinkArm::Regressor TwoLinkArm::regressor(const JVec& q, const JVec& qdot, const JVec& v,
                                            const JVec& a) const {
  const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
  const double c1 = std::cos(q(0)), c12 = std::cos(q(0) + q(1));
  Regressor Y;
  // Column 2 is the only one that depends on the Coriolis form.
  const double y12 = (form_ == CoriolisForm::kChristoffel)
                         ? -(2.0 * a(0) + a(1)) * c2 + s2 * (qdot(1) * v(0) + (qdot(0) + qdot(1)) * v(1))
                         : -(2.0 * a(0) + a(1)) * c2 + s2 * (qdot(1) * v(1) + 2.0 * v(0) * qdot(1));
  Y << -a(0), y12, -a(1), -g_ * c12, -g_ * c1,  //
      0.0, -a(0) * c2 - qdot(0) * v(0) * s2, -(a(0) + a(1)), -g_ * c12, 0.0;
  return Y;
}

TwoLinkArm::JVec TwoLinkArm::forward_dynamics(const JVec& q, const JVec& qdot, const JVec& tau,
                                              const PVec& th, bool with_gravity) const {
  double s1, c1, s2, c2;
  ::sincos(q(0), &s1, &c1);
  ::sincos(q(1), &s2, &c2);
  // M (4.1)
  const double m11 = th(0) + 2.0 * th(1) * c2, m12 = th(2) + th(1) * c2, m22 = th(2);
  // C qdot is the same for both Coriolis forms (digest C2): h [-(2 q1d + q2d) q2d, q1d^2].
  const double h = th(1) * s2;
  double b1 = tau(0) + h * (2.0 * qdot(0) + qdot(1)) * qdot(1);
  double b2 = tau(1) - h * qdot(0) * qdot(0);
  if (with_gravity) {
    const double c12 = c1 * c2 - s1 * s2;  // cos(q1 + q2)
    b1 -= g_ * (th(3) * c12 + th(4) * c1);
    b2 -= g_ * th(3) * c12;
  }
  const double det = m11 * m22 - m12 * m12;
  return JVec((m22 * b1 - m12 * b2) / det, (m11 * b2 - m12 * b1) / det);
}

}  // namespace teleop
