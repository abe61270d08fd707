#pragma once
// Wave variables of §6.1 (Niemeyer & Slotine 1991, 2004), per joint: the transform (6.2), its
// inverse (6.3), and the two ports of the channel in the dimensionally correct form of (6.4).
// The master port has impedance causality (velocity in, force out); the slave port has admittance
// causality (wave in, velocity command out) and closes a local velocity loop. Pure, no allocation.
// The printed output equations (6.7) are not used: see docs/controllers/wave.md.
#include <cmath>

#include "teleop/types.hpp"

namespace teleop {

/// Power variables of one port: velocity xdot (rad/s) and force F (N m).
struct PowerVariables {
  JointVec xdot, F;
};

/// Wave variables of one port: u travels master -> slave, v slave -> master (units sqrt(W)).
struct WaveVariables {
  JointVec u, v;
};

/// (6.2): u = (b xdot + F) / sqrt(2b), v = (b xdot - F) / sqrt(2b), element-wise, b > 0.
inline WaveVariables wave_encode(const JointVec& b, const JointVec& xdot, const JointVec& F) {
  const JointVec s = (2.0 * b).cwiseSqrt();
  return {(b.cwiseProduct(xdot) + F).cwiseQuotient(s), (b.cwiseProduct(xdot) - F).cwiseQuotient(s)};
}

/// (6.3): b xdot = sqrt(b/2) (u + v), F = sqrt(b/2) (u - v).
inline PowerVariables wave_decode(const JointVec& b, const JointVec& u, const JointVec& v) {
  const JointVec h = (0.5 * b).cwiseSqrt();
  return {h.cwiseProduct(u + v).cwiseQuotient(b), h.cwiseProduct(u - v)};
}

/// Master port: from the measured master velocity and the received v_m, the force F_m the channel
/// exerts against the master's motion and the wave u_m it sends.
class WaveMasterPort {
 public:
  struct Output {
    JointVec F;  ///< F_m = b qdot_m - sqrt(2b) v_m (6.4)
    JointVec u;  ///< u_m = sqrt(2b) qdot_m - v_m (6.4), equal to (6.2) with F_m
  };
  /// b > 0 per joint (checked by the config).
  explicit WaveMasterPort(const JointVec& b) : b_(b), s_((2.0 * b).cwiseSqrt()) {}

  Output step(const JointVec& qdot_m, const JointVec& v_m) const {
    return {b_.cwiseProduct(qdot_m) - s_.cwiseProduct(v_m), s_.cwiseProduct(qdot_m) - v_m};
  }
  /// Power the master puts into the channel: qdot_m . F_m = 1/2 (|u_m|^2 - |v_m|^2) (6.1).
  static double power_in(const JointVec& qdot_m, const Output& o) { return qdot_m.dot(o.F); }
  const JointVec& b() const { return b_; }

 private:
  JointVec b_, s_;
};

/// Slave port with its local velocity loop F_s = kv (qdot_sd - qdot_s). The port's (6.3) gives
/// qdot_sd = (sqrt(2b) u_s - F_s) / b; solving both together (no one-period algebraic lag):
/// qdot_sd = (sqrt(2b) u_s + kv qdot_s) / (b + kv), and v_s = u_s - sqrt(2/b) F_s ((6.2) with F_s).
class WaveSlavePort {
 public:
  struct Output {
    JointVec qdot_sd;  ///< decoded velocity command (rad/s)
    JointVec F;        ///< F_s: the local loop's torque on the slave, the port's force (N m)
    JointVec v;        ///< v_s, sent back to the master
  };
  /// b > 0, kv >= 0 per joint (checked by the config).
  WaveSlavePort(const JointVec& b, const JointVec& kv) : b_(b), kv_(kv), s_((2.0 * b).cwiseSqrt()) {}

  Output step(const JointVec& u_s, const JointVec& qdot_s) const {
    Output o;
    o.qdot_sd = (s_.cwiseProduct(u_s) + kv_.cwiseProduct(qdot_s)).cwiseQuotient(b_ + kv_);
    o.F = kv_.cwiseProduct(o.qdot_sd - qdot_s);
    o.v = u_s - 2.0 * o.F.cwiseQuotient(s_);  // sqrt(2/b) = 2 / sqrt(2b)
    return o;
  }
  /// The wave the slave returns while it does not track (safe hold): v_s = 0, the channel
  /// terminated by its own impedance b (no reflection; the port absorbs 1/2 |u_s|^2 >= 0).
  JointVec matched_termination() const { return JointVec::Zero(b_.size()); }
  /// Power the channel delivers to the slave side: qdot_sd . F_s = 1/2 (|u_s|^2 - |v_s|^2) (6.1).
  static double power_out(const Output& o) { return o.qdot_sd.dot(o.F); }

 private:
  JointVec b_, kv_, s_;
};

}  // namespace teleop
