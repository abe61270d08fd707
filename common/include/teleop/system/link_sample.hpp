#pragma once
// What crosses the channel every control period, for every controller.type (issue 7). Each
// controller fills the fields it transmits and reads the ones the other side fills; the rest stay
// zero. One type per direction keeps the loop cores, the simulator's delay lines and the node
// traits the same for every scheme.
//
//   controller   forward (master -> slave)        backward (slave -> master)       wire types (idl/)
//   arc          q = q_m (§3.3)                   theta_ext = theta_ext_hat (3.38)  MasterState / EnvEstimate
//   wave         w = u_m (6.6); q = q_m *         w = v_s (6.6); q = q_s *          WaveVariable / WaveVariable
//   hashemzadeh  q, qdot = q_m, qdot_m (6.12)     q, qdot = q_s, qdot_s (6.12)       MasterState / SlaveState
//   tdpa         q, qdot = q_m, qdot_m;           effort = F_s; energy = E_s^in;     MasterState / SlaveState
//                energy = E_m^in (TDPN)           q, qdot = q_s, qdot_s *
//
// * measurement only: carried so that e_ps = q_s - q_m(t - T1) is recorded the same way for every
//   controller; the wave scheme does not use it for control.
#include "teleop/config/experiment_config.hpp"
#include "teleop/types.hpp"
#include "teleop/util/bounded_copy.hpp"

namespace teleop {

// Every joint vector has the arm model's n entries; ForwardSample(n) / BackwardSample(n) are all zero.
struct ForwardSample {  // master -> slave
  using JVec = JointVec;
  ForwardSample() = default;
  explicit ForwardSample(int n) : q(JVec::Zero(n)), qdot(JVec::Zero(n)), w(JVec::Zero(n)), energy(JVec::Zero(n)) {}
  // Copied several times a tick (channel, receiver): element by element (util/bounded_copy.hpp).
  ForwardSample(const ForwardSample& o) { *this = o; }
  ForwardSample& operator=(const ForwardSample& o) {
    assign_bounded(q, o.q);
    assign_bounded(qdot, o.qdot);
    assign_bounded(w, o.w);
    assign_bounded(energy, o.energy);
    return *this;
  }
  JVec q;       ///< q_m (rad)
  JVec qdot;    ///< qdot_m (rad/s)
  JVec w;       ///< wave variable u_m (sqrt(N m rad/s)... (6.2) units: sqrt(W))
  JVec energy;  ///< energy the master port has put into the channel so far, per joint (J)
};

struct BackwardSample {  // slave -> master
  using JVec = JointVec;
  BackwardSample() = default;
  explicit BackwardSample(int n)
      : q(JVec::Zero(n)), qdot(JVec::Zero(n)), w(JVec::Zero(n)), effort(JVec::Zero(n)), energy(JVec::Zero(n)) {}
  BackwardSample(const BackwardSample& o) { *this = o; }
  BackwardSample& operator=(const BackwardSample& o) {
    theta_ext = o.theta_ext;
    assign_bounded(q, o.q);
    assign_bounded(qdot, o.qdot);
    assign_bounded(w, o.w);
    assign_bounded(effort, o.effort);
    assign_bounded(energy, o.energy);
    return *this;
  }
  EnvVec theta_ext = EnvVec::Zero();  ///< theta_ext_hat = [B, K, C] (3.38)
  JVec q;              ///< q_s (rad)
  JVec qdot;           ///< qdot_s (rad/s)
  JVec w;              ///< wave variable v_s (6.2)
  JVec effort;         ///< force (torque) the slave side returns, e.g. F_s (N m)
  JVec energy;         ///< energy the slave port has put into the channel so far, per joint (J)
};

}  // namespace teleop
