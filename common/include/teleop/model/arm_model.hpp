#pragma once
// Rigid-arm dynamics interface: M(q) qddot + C(q, qdot) qdot + G(q) = tau (2.10), linear in theta.
#include <Eigen/Cholesky>

#include "teleop/types.hpp"

namespace teleop {

/// An N-joint arm whose dynamics are linear in P parameters theta (Property 3, 2.6).
/// Pure functions of their arguments; no allocation (fixed-size Eigen types).
template <int N, int P>
class ArmModel {
 public:
  static constexpr int kJoints = N;
  static constexpr int kParams = P;
  using JVec = Vec<N>;
  using JMat = Mat<N, N>;
  using PVec = Vec<P>;
  using Regressor = Mat<N, P>;

  virtual ~ArmModel() = default;
  /// M(q): inertia matrix, symmetric positive definite (Property 1).
  virtual JMat inertia(const JVec& q, const PVec& theta) const = 0;
  /// C(q, qdot): Coriolis/centrifugal matrix.
  virtual JMat coriolis(const JVec& q, const JVec& qdot, const PVec& theta) const = 0;
  /// G(q): gravity torque vector.
  virtual JVec gravity(const JVec& q, const PVec& theta) const = 0;
  /// Y(q, qdot, qdot_o, qddot_o) with M qddot_o + C(q, qdot) qdot_o + G = -Y theta (3.10).
  virtual Regressor regressor(const JVec& q, const JVec& qdot, const JVec& qdot_o,
                              const JVec& qddot_o) const = 0;

  /// Forward dynamics: qddot = M^-1 (tau - C qdot - G), or without G (the target model, G_d = 0).
  /// Arms may override it with a fused closed form; the generic one is the reference.
  virtual JVec forward_dynamics(const JVec& q, const JVec& qdot, const JVec& tau, const PVec& theta,
                                bool with_gravity = true) const {
    JVec rhs = tau - coriolis(q, qdot, theta) * qdot;
    if (with_gravity) rhs -= gravity(q, theta);
    return inertia(q, theta).ldlt().solve(rhs);
  }
};

}  // namespace teleop
