#pragma once
// Rigid-arm dynamics in the shape of Pinocchio's Model/Data (issue 8): an immutable ArmModel, a
// preallocated ArmData workspace, and free functions. The arm obeys
//   M(q) qddot + C(q, qdot) qdot + D qdot + G(q) = tau        (2.10; D: the viscous joint damping
// of the linear plant of §6.1 (6.8), zero for the two-link arm), linear in the model's theta:
//   Y(q, qdot, qdot_o, qddot_o) theta = M qddot_o + C qdot_o + D qdot_o + G.
// This is the regressor convention of Pinocchio and KDL; the thesis's (3.10) writes -Y theta.
// Results live in ArmData and stay valid until the next call with the same ArmData. Nothing
// allocates after ArmData's construction (bounded Eigen types, types.hpp).
// Every model carries its base parameters (base_parameters.hpp): the adaptive laws adapt
// theta_b = base().reduce(theta) with Y_b = Y[:, base().columns]; for two_link and linear the
// base set is the whole theta in order (their regressors have full column rank).
#include <memory>
#include <optional>

#include "teleop/model/base_parameters.hpp"
#include "teleop/model/serial_chain.hpp"
#include "teleop/types.hpp"

namespace teleop {

class ArmModel {
 public:
  /// The thesis's planar two-link arm with point masses at the link ends (2.10, 4.1, 4.3);
  /// theta: the 5 of (4.3). form: which C(q, qdot) (digest C2); the regressor matches it.
  static ArmModel two_link(double g = 9.81, CoriolisForm form = CoriolisForm::kChristoffel);
  /// Decoupled J_j qddot_j + B_j qdot_j = tau_j, the plants of §6.1 (6.8), (6.9);
  /// theta = [J_1..J_n, B_1..B_n]. 1 <= n <= kMaxJoints.
  static ArmModel linear(int n);
  /// A serial chain (urdf_chain.hpp), shared and immutable; theta: its 10 n standard parameters
  /// (serial_chain.hpp), chain.pi the true ones. C(q, qdot): the chain's Christoffel-consistent one.
  static ArmModel chain(SerialChain chain);

  /// theta = [l2^2 m2 + l1^2 (m1+m2), l1 l2 m2, l2^2 m2, l2 m2, l1 (m1+m2)] (4.3).
  static ParamVec two_link_theta(double m1, double m2, double l1, double l2);
  /// theta = [J; B] of the linear model.
  static ParamVec linear_theta(const JointVec& J, const JointVec& B);

  /// The same arm with another Coriolis factorisation (two_link; the others have one).
  ArmModel with_coriolis(CoriolisForm form) const {
    ArmModel m = *this;
    m.form_ = form;
    return m;
  }

  ArmModelKind kind() const { return kind_; }
  int joints() const { return n_; }  ///< n
  int params() const { return p_; }  ///< P, the length of theta
  double g() const { return g_; }    ///< gravity (two_link), m/s^2
  CoriolisForm coriolis_form() const { return form_; }
  /// True if G(q) can be non-zero (two-link arm, serial chain; the linear plant has no gravity).
  bool has_gravity() const { return kind_ != ArmModelKind::kLinear; }
  /// The serial chain (kind kChain), or nullptr.
  const SerialChain* serial_chain() const { return chain_.get(); }
  /// The base parameters of the regressor (Gautier 1990, base_parameters.hpp): P_b = base().size().
  const BaseParameters& base() const { return *base_; }
  int base_params() const { return base_->size(); }  ///< P_b
  /// True if the base set is the whole theta in order (theta_b = theta).
  bool base_is_full() const { return base_->others.empty(); }

 private:
  ArmModel(ArmModelKind kind, int n, int p, double g, CoriolisForm form)
      : kind_(kind), n_(n), p_(p), g_(g), form_(form) {}
  void compute_base();
  ArmModelKind kind_;
  int n_, p_;
  double g_;
  CoriolisForm form_;
  std::shared_ptr<const SerialChain> chain_;
  std::shared_ptr<const BaseParameters> base_;
};

/// Workspace of one model: every result of the free functions lives here.
struct ArmData {
  explicit ArmData(const ArmModel& model);
  JointMat M, C;
  JointVec G, damping, qddot, zero_n;
  RegressorMat Y, Y_b;
  std::optional<ChainData> chain;  // kind kChain
};

inline int joints(const ArmModel& model) { return model.joints(); }
inline int params(const ArmModel& model) { return model.params(); }

/// M(q): symmetric positive definite (Property 1).
const JointMat& inertia(const ArmModel& model, ArmData& data, const JointVec& q, const ParamVec& theta);
/// C(q, qdot), with Mdot - 2C skew-symmetric in the Christoffel form (Property 2, digest C2).
const JointMat& coriolis(const ArmModel& model, ArmData& data, const JointVec& q, const JointVec& qdot,
                         const ParamVec& theta);
/// G(q) (4.1, digest C1).
const JointVec& gravity(const ArmModel& model, ArmData& data, const JointVec& q, const ParamVec& theta);
/// D v: the viscous joint damping torque at the velocity v (linear plant (6.8); zero for two_link).
const JointVec& damping(const ArmModel& model, ArmData& data, const JointVec& v, const ParamVec& theta);
/// qddot = M^-1 (tau - C qdot - D qdot - G), or without G (the target model, G_d = 0).
const JointVec& forward_dynamics(const ArmModel& model, ArmData& data, const JointVec& q, const JointVec& qdot,
                                 const JointVec& tau, const ParamVec& theta, bool with_gravity = true);
/// Y(q, qdot, qdot_o, qddot_o), n x P, with Y theta = M qddot_o + C(q, qdot) qdot_o + D qdot_o + G.
const RegressorMat& regressor(const ArmModel& model, ArmData& data, const JointVec& q, const JointVec& qdot,
                              const JointVec& qdot_o, const JointVec& qddot_o);

/// Y_b(q, qdot, qdot_o, qddot_o) = Y[:, base().columns], n x P_b: Y_b theta_b = Y theta (data.Y itself
/// when the base set is the whole theta in order).
const RegressorMat& base_regressor(const ArmModel& model, ArmData& data, const JointVec& q, const JointVec& qdot,
                                   const JointVec& qdot_o, const JointVec& qddot_o);
/// G(q) from base parameters: Y_b(q, 0, 0, 0) theta_b (gravity(q, theta_b) when theta_b = theta).
const JointVec& base_gravity(const ArmModel& model, ArmData& data, const JointVec& q, const ParamVec& theta_b);

}  // namespace teleop
