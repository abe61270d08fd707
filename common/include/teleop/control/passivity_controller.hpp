#pragma once
// Passivity observer and controller of one port of the delayed two-port (TDPN: Ryu, Artigas,
// Preusche, Mechatronics 2010; Artigas et al., IROS 2011). The network stays passive if the energy a
// port gives out never exceeds the energy the other port has put in, as far as it has arrived:
//   E_s^out(k) <= E_m^in(k - D_f(k)),   E_m^out(k) <= E_s^in(k - D_b(k)).
// The observer is W = E_other^in(received) - E_own^out. A port that takes a velocity and returns a
// force (impedance causality: the master arm) gets a series damping e' = e + alpha qdot (Ryu et al.
// 2004), alpha chosen so that the period's predicted output -e' qdot dt is exactly max(W, 0): the
// excess is dissipated in the same period, not one late. A port that puts out a velocity (admittance
// causality: the velocity channel's slave end) gets a parallel element that scales the velocity
// down (ParallelPassivityController below).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "teleop/types.hpp"

namespace teleop {

struct PassivityControllerParams {
  JointVec alpha_max;  ///< largest series damping per joint (N m s/rad), >= 0; n entries
  bool enabled = true;                      ///< false: observe only, the effort passes unchanged
  double dt = 1e-3;                         ///< control period (s), > 0
};

class PassivityController {
 public:
  using JVec = JointVec;
  using Params = PassivityControllerParams;

  struct Result {
    JVec effort;      ///< e' = e + alpha qdot, the effort the port applies this period
    JVec alpha;       ///< series damping added this period (0 where none was needed)
    int saturated = 0;  ///< joints where alpha needed more than alpha_max (the excess stays)
  };

  explicit PassivityController(const Params& p) : p_(p) {
    if (!(p.dt > 0.0) || !std::isfinite(p.dt)) throw std::invalid_argument("PassivityController: dt must be > 0");
    for (int j = 0; j < p.alpha_max.size(); ++j)
      if (!(p.alpha_max(j) >= 0.0) || !std::isfinite(p.alpha_max(j)))
        throw std::invalid_argument("PassivityController: alpha_max must be finite and >= 0");
  }

  /// Observed energy W = E_other^in(received) - E_own^out, per joint (J).
  static JVec observe(const JVec& other_in_received, const JVec& own_out) { return other_in_received - own_out; }

  /// The effort for this period from the coupling's effort e, the port velocity qdot and the
  /// observer W before the period: where -e qdot dt > max(W, 0), alpha = (-e qdot dt - max(W, 0)) /
  /// (qdot^2 dt), so -e' qdot dt = max(W, 0) and |alpha qdot| <= |e| (e' lies between e and 0).
  Result apply(const JVec& e, const JVec& qdot, const JVec& W) const {
    Result r{e, JVec::Zero(e.size()), 0};
    if (!p_.enabled) return r;
    for (int j = 0; j < e.size(); ++j) {
      const double out_pred = -e(j) * qdot(j) * p_.dt, budget = std::max(W(j), 0.0);
      const double v2dt = qdot(j) * qdot(j) * p_.dt;
      if (!(out_pred > budget) || !(v2dt > 0.0)) continue;
      const double a = (out_pred - budget) / v2dt;
      if (a > p_.alpha_max(j)) {  // the bound leaves part of the excess undissipated
        r.alpha(j) = p_.alpha_max(j);
        r.effort(j) = e(j) + p_.alpha_max(j) * qdot(j);
        ++r.saturated;
      } else {  // e' = e + alpha qdot with the output exactly the budget (0 exactly when W <= 0)
        r.alpha(j) = a;
        r.effort(j) = -budget / (qdot(j) * p_.dt);
      }
    }
    return r;
  }

  const Params& params() const { return p_; }

 private:
  Params p_;
};

/// The parallel element at an admittance-causality port whose effort depends on its own velocity
/// as F(v) = F0 + kd v (a PD coupling fed by the velocity v). The port's output over the period is
/// F(v') v' dt; where F(v) v dt > max(W, 0), v' = lambda v with the largest lambda in [0, 1] that
/// makes it exactly max(W, 0). The diverted part (1 - lambda) v is the element's flow, its
/// dissipation the excess; the velocity is never reversed, so no bound on the element is needed.
class ParallelPassivityController {
 public:
  using JVec = JointVec;
  struct Result {
    JVec velocity;  ///< v' = lambda v
    JVec lambda;    ///< 1 where nothing was dissipated
  };

  ParallelPassivityController(bool enabled, double dt) : enabled_(enabled), dt_(dt) {
    if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("ParallelPassivityController: dt must be > 0");
  }

  /// Needs kd >= 0 per joint; W is the observer before the period (J).
  Result apply(const JVec& f0, const JVec& kd, const JVec& v, const JVec& W) const {
    Result r{v, JVec::Ones(v.size())};
    if (!enabled_) return r;
    for (int j = 0; j < v.size(); ++j) {
      const double budget = std::max(W(j), 0.0);
      const double a = kd(j) * v(j) * v(j) * dt_, b = f0(j) * v(j) * dt_;  // output(lambda) = a lambda^2 + b lambda
      if (a + b <= budget) continue;
      // output(0) = 0 <= budget < output(1) and output is convex: one root in [0, 1).
      const double lam = a > 0.0 ? (-b + std::sqrt(b * b + 4.0 * a * budget)) / (2.0 * a) : budget / b;
      r.lambda(j) = std::clamp(lam, 0.0, 1.0);
      r.velocity(j) = r.lambda(j) * v(j);
    }
    return r;
  }

 private:
  bool enabled_;
  double dt_;
};

}  // namespace teleop
