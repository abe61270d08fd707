#pragma once
// The two-link arm's closed forms (2.10, 4.1, 4.3) on any Eigen vector type: the run-time-sized
// ArmModel functions (arm_model.cpp) and the fixed-size hot path (arm_eval.hpp) both call these,
// so there is one 2-link code path with two instantiations. th: the 5 of (4.3); g: gravity.
#include <cmath>
#include <limits>

#include "teleop/types.hpp"
#include "teleop/util/lanes.hpp"
#include "teleop/util/sincos_near.hpp"

namespace teleop::two_link {

/// sin and cos of q1 and q2: all the trigonometry of the closed forms (cos(q1 + q2) by the angle sum).
struct Trig {
  SinCos q1, q2;
};
/// sincos_of's at q (sincos_small.hpp's polynomials for |q_j| <= pi/4, glibc's beyond).
template <class Q>
Trig trig_of(const Q& q) {
  return Trig{sincos_of(q(0)), sincos_of(q(1))};
}
/// q with sincos_of's trigonometry: the anchor of trig_near.
struct TrigAnchor {
  SinCosAnchor q1, q2;
};
template <class Q>
TrigAnchor trig_anchor(const Q& q) {
  return TrigAnchor{sincos_anchor(q(0)), sincos_anchor(q(1))};
}
/// At q near the anchor (sincos_near.hpp): RK4's stages around the step's q.
template <class Q>
Trig trig_near(const TrigAnchor& a, const Q& q) {
  Trig t;
  sincos_near2(a.q1, a.q2, q(0), q(1), t.q1, t.q2);  // both angles' series at once
  return t;
}

/// Two arms' trigonometry in lanes (lane 0 one arm, lane 1 the other): the simulator's two plants
/// in one RK4 (SimulatedArm::advance_pair).
struct TrigLanes {
  Lanes s1, c1, s2, c2;  // sin, cos of q1 and of q2
};
/// Two arms' anchors (trig_anchor of each) at q1, q2 in lanes, with each arm's for trig_near.
struct TrigAnchorLanes {
  SinCosAnchorLanes q1, q2;
  TrigAnchor a, b;  // lane 0's, lane 1's
};
inline TrigAnchorLanes trig_anchor_lanes(const Lanes& q1, const Lanes& q2) {
  TrigAnchorLanes t;
  t.q1 = sincos_anchor_lanes(q1);
  t.q2 = sincos_anchor_lanes(q2);
  t.a = TrigAnchor{t.q1.lane(0), t.q2.lane(0)};
  t.b = TrigAnchor{t.q1.lane(1), t.q2.lane(1)};
  return t;
}
/// trig_near of both arms at q1, q2 (lanes): each lane is trig_near's result bit for bit. The four
/// angles' series in two registers when all four are within their bounds, else trig_near per arm.
inline TrigLanes trig_near_lanes(const TrigAnchorLanes& a, const Lanes& q1, const Lanes& q2) {
  TrigLanes t;
#if defined(__SSE2__)
  if (sincos_series_lanes(q1.v, a.q1.x0.v, a.q1.s.v, a.q1.c.v, a.q1.bound.v, t.s1.v, t.c1.v) &&
      sincos_series_lanes(q2.v, a.q2.x0.v, a.q2.s.v, a.q2.c.v, a.q2.bound.v, t.s2.v, t.c2.v))
    return t;
#endif
  const Trig ta = trig_near(a.a, Vec<2>(q1.lane0(), q2.lane0())), tb = trig_near(a.b, Vec<2>(q1.lane1(), q2.lane1()));
  return TrigLanes{Lanes(ta.q1.s, tb.q1.s), Lanes(ta.q1.c, tb.q1.c), Lanes(ta.q2.s, tb.q2.s), Lanes(ta.q2.c, tb.q2.c)};
}

/// M(q) (4.1).
template <class Q, class Th, class M>
void inertia(const Q& q, const Th& th, M& out) {
  const double c2 = std::cos(q(1));
  out(0, 0) = th(0) + 2.0 * th(1) * c2;
  out(0, 1) = th(2) + th(1) * c2;
  out(1, 0) = th(2) + th(1) * c2;
  out(1, 1) = th(2);
}

/// C(q, qdot) in the Christoffel form (digest C2: Mdot - 2C skew-symmetric) or the printed one of (4.1).
template <class Q, class Th, class C>
void coriolis(const Q& q, const Q& qdot, const Th& th, CoriolisForm form, C& out) {
  const double h = th(1) * std::sin(q(1));
  if (form == CoriolisForm::kChristoffel) {
    out(0, 0) = -h * qdot(1);
    out(0, 1) = -h * (qdot(0) + qdot(1));
  } else {  // same C qdot, not skew-symmetric
    out(0, 0) = -2.0 * h * qdot(1);
    out(0, 1) = -h * qdot(1);
  }
  out(1, 0) = h * qdot(0);
  out(1, 1) = 0.0;
}

/// G(q) (4.1, digest C1: g on both terms).
template <class Q, class Th, class G>
void gravity(const Q& q, const Th& th, double g, G& out) {
  const double c12 = std::cos(q(0) + q(1));
  out(0) = g * (th(3) * c12 + th(4) * std::cos(q(0)));
  out(1) = g * th(3) * c12;
}

/// qddot = M^-1 (tau - C qdot - G), fused, on any scalar S with + - * / (double, or lanes.hpp's Lanes:
/// two arms at once, each lane the same IEEE operations in the same order): sin and cos of q1 (s1, c1)
/// and q2 (s2, c2), qdot, tau and th as S. An explicit 2x2 solve; without G for the target model
/// (G_d = 0, digest 5), which needs no q1 trigonometry (s1, c1 unused).
template <class S>
inline void forward_terms(const S& s1, const S& c1, const S& s2, const S& c2, const S& qd1, const S& qd2,
                          const S& tau1, const S& tau2, const S (&th)[5], const S& g, bool with_gravity, S& qdd1,
                          S& qdd2) {
  const S m11 = th[0] + 2.0 * th[1] * c2, m12 = th[2] + th[1] * c2, m22 = th[2];  // M (4.1)
  // C qdot is the same for both Coriolis forms (digest C2): h [-(2 q1d + q2d) q2d, q1d^2].
  const S h = th[1] * s2;
  S b1 = tau1 + h * (2.0 * qd1 + qd2) * qd2;
  S b2 = tau2 - h * qd1 * qd1;
  if (with_gravity) {
    const S c12 = c1 * c2 - s1 * s2;  // cos(q1 + q2)
    b1 = b1 - g * (th[3] * c12 + th[4] * c1);
    b2 = b2 - g * th[3] * c12;
  }
  const S inv_det = 1.0 / (m11 * m22 - m12 * m12);  // one division for both rows
  qdd1 = (m22 * b1 - m12 * b2) * inv_det;
  qdd2 = (m11 * b2 - m12 * b1) * inv_det;
}

/// forward_terms from the trigonometry t of q, on Eigen vectors.
template <class Q, class Th, class A>
void forward(const Trig& t, const Q& qdot, const Q& tau, const Th& th, double g, bool with_gravity, A& qddot) {
  const double th5[5] = {th(0), th(1), th(2), th(3), th(4)};
  double a1, a2;
  forward_terms(t.q1.s, t.q1.c, t.q2.s, t.q2.c, qdot(0), qdot(1), tau(0), tau(1), th5, g, with_gravity, a1, a2);
  qddot(0) = a1;
  qddot(1) = a2;
}
/// The same at q (sincos_of q2, and of q1 with gravity).
template <class Q, class Th, class A>
void forward(const Q& q, const Q& qdot, const Q& tau, const Th& th, double g, bool with_gravity, A& qddot) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const Trig t{with_gravity ? sincos_of(q(0)) : SinCos{kNaN, kNaN}, sincos_of(q(1))};
  forward(t, qdot, tau, th, g, with_gravity, qddot);
}

/// Y(q, qdot, v, a), 2 x 5, with Y theta = M a + C(q, qdot) v + G (arm_model.hpp's convention).
template <class Q, class Y>
void regressor(const Q& q, const Q& qdot, const Q& v, const Q& a, double g, CoriolisForm form, Y& out) {
  const Trig t = trig_of(q);  // one sincos per angle
  const double s2 = t.q2.s, c2 = t.q2.c, c1 = t.q1.c;
  const double c12 = c1 * c2 - t.q1.s * s2;  // cos(q1 + q2) by the angle sum
  // Column 2 is the only one that depends on the Coriolis form.
  const double y12 = (form == CoriolisForm::kChristoffel)
                         ? (2.0 * a(0) + a(1)) * c2 - s2 * (qdot(1) * v(0) + (qdot(0) + qdot(1)) * v(1))
                         : (2.0 * a(0) + a(1)) * c2 - s2 * (qdot(1) * v(1) + 2.0 * v(0) * qdot(1));
  out(0, 0) = a(0);
  out(0, 1) = y12;
  out(0, 2) = a(1);
  out(0, 3) = g * c12;
  out(0, 4) = g * c1;
  out(1, 0) = 0.0;
  out(1, 1) = a(0) * c2 + qdot(0) * v(0) * s2;
  out(1, 2) = a(0) + a(1);
  out(1, 3) = g * c12;
  out(1, 4) = 0.0;
}

}  // namespace teleop::two_link
