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
#include <initializer_list>

#include "teleop/config/experiment_config.hpp"
#include "teleop/report/packed_values.hpp"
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
  /// Doubles of a packed sample of n joints (the simulator's delay lines hold samples packed, n-sized).
  static constexpr int packed_size(int n) { return 4 * n; }
  /// The fields in order q, qdot, w, energy, n each (every field has n entries).
  void pack(double* dst, int n) const { n == 2 ? pack_n<2>(dst, n) : pack_n<0>(dst, n); }
  /// The inverse of pack(): every field n entries.
  void unpack(const double* src, int n) { n == 2 ? unpack_n<2>(src, n) : unpack_n<0>(src, n); }
  template <int N>  // pack_values: N > 0 fixes n
  void pack_n(double* dst, int n) const {
    for (const JVec* v : {&q, &qdot, &w, &energy}) dst = pack_values<N>(dst, *v, n);
  }
  template <int N>
  void unpack_n(const double* src, int n) {
    for (JVec* v : {&q, &qdot, &w, &energy}) src = unpack_values<N>(src, *v, n);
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
  /// Doubles of a packed sample of n joints: theta_ext, then five n-entry fields.
  static constexpr int packed_size(int n) { return 3 + 5 * n; }
  /// theta_ext, then q, qdot, w, effort, energy, n each (every field has n entries).
  void pack(double* dst, int n) const { n == 2 ? pack_n<2>(dst, n) : pack_n<0>(dst, n); }
  /// The inverse of pack(): every joint field n entries.
  void unpack(const double* src, int n) { n == 2 ? unpack_n<2>(src, n) : unpack_n<0>(src, n); }
  template <int N>  // pack_values: N > 0 fixes n
  void pack_n(double* dst, int n) const {
    for (int i = 0; i < 3; ++i) *dst++ = theta_ext(i);
    for (const JVec* v : {&q, &qdot, &w, &effort, &energy}) dst = pack_values<N>(dst, *v, n);
  }
  template <int N>
  void unpack_n(const double* src, int n) {
    for (int i = 0; i < 3; ++i) theta_ext(i) = *src++;
    for (JVec* v : {&q, &qdot, &w, &effort, &energy}) src = unpack_values<N>(src, *v, n);
  }
  EnvVec theta_ext = EnvVec::Zero();  ///< theta_ext_hat = [B, K, C] (3.38)
  JVec q;              ///< q_s (rad)
  JVec qdot;           ///< qdot_s (rad/s)
  JVec w;              ///< wave variable v_s (6.2)
  JVec effort;         ///< force (torque) the slave side returns, e.g. F_s (N m)
  JVec energy;         ///< energy the slave port has put into the channel so far, per joint (J)
};

}  // namespace teleop
