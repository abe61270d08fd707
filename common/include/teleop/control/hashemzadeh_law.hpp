#pragma once
// One side of the adaptive controller of Hashemzadeh, Hassanzadeh, Tavakoli and Sharifi (IROS 2012)
// as printed in §6.2, in the project's regressor convention (3.10):
//   e_p  = q_r(t - T) - q                       position error to the delayed remote side (6.12)
//   e_v  = qdot_r(t - T) - qdot                 velocity error (6.14)
//   eps  = qdot - e_p                           (6.14)
//   u    = Y_th(q, qdot, e_p, edot_p) theta_hat + tau_bar,   Y_th theta_hat = -(M_hat edot_p + C_hat e_p + g_hat)
//   tau_bar = K eps - 1/2 edot_p - 1/2 e_v
//             - e_v^T (e_p + edot_p - e_v) / (2 max(|eps|^2, eps_min^2)) eps + K_Delta sgn(eps)   (6.13)
//   theta_hat_dot = +Gamma Y^T eps              derived (§6.2 prints no law; docs/controllers/hashemzadeh.md)
// Both arms get the actuator torque -u: master tau_m = u (6.11) enters (6.10) as -tau_m; slave tau_s = -u (6.11).
// With it M epsdot + C eps = -Y (theta_hat - theta) - tau_bar, and V = 1/2 eps^T M eps +
// 1/2 theta_tilde^T Gamma^-1 theta_tilde has Vdot = -eps^T tau_bar (Property 2, Christoffel C).
// eps_min > 0 replaces the printed branch tau_bar = 0 at |eps| = 0: the quotient stays bounded by
// |e_v^T (e_p + edot_p - e_v)| / (2 eps_min) and the torque is continuous in eps.
#include <algorithm>
#include <stdexcept>

#include "teleop/control/adaptive_robust_law.hpp"
#include "teleop/control/sign_function.hpp"
#include "teleop/model/arm_model.hpp"

namespace teleop {

class HashemzadehLaw {
 public:
  using JVec = JointVec;
  using PVec = ParamVec;

  struct Params {
    JVec K;        ///< K_m / K_s, n entries (3 I in (6.13))
    JVec K_delta;  ///< K_Delta_m / K_Delta_s, n entries (3 I in (6.13))
    PVec gamma;    ///< diagonal of Gamma, P_b entries (base parameters, as AdaptiveRobustLaw; not given in §6.2)
    double boundary_layer = 0.0;         ///< phi > 0: sat(eps / phi) instead of sgn(eps)
    double eps_min = 0.05;               ///< rad/s, > 0: floor of |eps| in the quotient of (6.13)
    bool flipped_sign = false;           ///< true: theta_hat_dot = -Gamma Y^T eps (the wrong sign, for tests)
    UpdateOrder order = UpdateOrder::kUpdateFirst;  ///< estimate first, then torque (digest 5)
  };

  /// The delayed remote side as this side sees it, and edot_p (how the caller forms it: see the doc).
  struct Errors {
    JVec e_p;     ///< q_r(t - T) - q (6.12)
    JVec edot_p;  ///< time derivative of e_p, the reference acceleration of (6.11)
    JVec e_v;     ///< qdot_r(t - T) - qdot (6.14)
  };

  struct Output {
    JVec u;        ///< Y theta_hat + tau_bar; the arm's actuator torque is -u
    JVec tau_bar;  ///< the new input (6.13)
    JVec eps;      ///< qdot - e_p (6.14)
  };

  /// theta_hat0: the model's P_b base parameters (model.base().reduce(theta)).
  HashemzadehLaw(const ArmModel& model, const Params& p, const PVec& theta_hat0)
      : p_(checked(p)), law_(model, robust_gains(p_), theta_hat0) {}

  /// One control period of length dt at the measured (q, qdot). Updates theta_hat, then the torque.
  Output step(const JVec& q, const JVec& qdot, const Errors& e, double dt) {
    // qdot_o = e_p, qddot_o = edot_p: delta = qdot - e_p = eps; u = Y theta_hat + K eps + K_Delta sgn(eps).
    const auto r = law_.step(q, qdot, e.e_p, e.edot_p, dt);
    Output o;
    o.eps = r.delta;
    const JVec coupling = coupling_terms(o.eps, e);
    o.tau_bar = coupling + p_.K.cwiseProduct(o.eps);
    for (int i = 0; i < o.eps.size(); ++i) o.tau_bar(i) += p_.K_delta(i) * robust_switch(o.eps(i), p_.boundary_layer);
    o.u = r.u + coupling;
    return o;
  }

  /// -1/2 edot_p - 1/2 e_v - e_v^T (e_p + edot_p - e_v) / (2 max(|eps|^2, eps_min^2)) eps (6.13).
  JVec coupling_terms(const JVec& eps, const Errors& e) const {
    const double floor2 = p_.eps_min * p_.eps_min;
    const double q = e.e_v.dot(e.e_p + e.edot_p - e.e_v) / (2.0 * std::max(eps.squaredNorm(), floor2));
    return -0.5 * e.edot_p - 0.5 * e.e_v - q * eps;
  }

  const PVec& theta_hat() const { return law_.theta_hat(); }
  const Params& params() const { return p_; }

 private:
  static const Params& checked(const Params& p) {  // invariants; user input is checked by the config
    if (!(p.eps_min > 0.0)) throw std::invalid_argument("HashemzadehLaw: eps_min must be > 0");
    return p;
  }
  static AdaptiveRobustLaw::Gains robust_gains(const Params& p) {
    AdaptiveRobustLaw::Gains g;
    g.K2 = p.K;
    g.Kd = p.K_delta;
    g.gamma = p.gamma;
    g.boundary_layer = p.boundary_layer;
    g.sign = p.flipped_sign ? AdaptiveLawSign::kPrinted : AdaptiveLawSign::kResolved;
    g.order = p.order;
    return g;
  }

  Params p_;
  AdaptiveRobustLaw law_;
};

}  // namespace teleop
