#pragma once
// ArmEval<N>: an arm model and its workspace at a compile-time joint count (joint_count.hpp), the
// hot path's view of arm_model.hpp. N = kDynamicJoints: any ArmModel through its free functions
// and ArmData. N = 2: the two-link arm (4.1, 4.3) on fixed-size types through the same closed
// forms (two_link_terms.hpp). Results stay valid until the next call of the same function.
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "teleop/joint_count.hpp"
#include "teleop/model/arm_model.hpp"
#include "teleop/model/two_link_terms.hpp"

namespace teleop {

template <int N>
class ArmEval {
 public:
  using JVec = JointVecN<N>;
  using JMat = JointMatN<N>;
  using PVec = ParamVecN<N>;
  using YMat = RegressorMatN<N>;

  /// N = 2 takes only the two-link arm (std::invalid_argument otherwise).
  explicit ArmEval(const ArmModel& model) : model_(model), data_(model_) {
    if constexpr (N != kDynamicJoints) {
      if (model.kind() != ArmModelKind::kTwoLink)
        throw std::invalid_argument(std::string("ArmEval<2>: the fixed-size instantiation takes arm.model two_link only (got ") +
                                    (model.kind() == ArmModelKind::kLinear ? "linear" : "urdf") + ")");
    }
  }

  const ArmModel& model() const { return model_; }

  /// M(q) (Property 1).
  const JMat& inertia(const JVec& q, const PVec& th) {
    if constexpr (N == kDynamicJoints) return teleop::inertia(model_, data_, q, th);
    else {
      two_link::inertia(q, th, data_.M);
      return data_.M;
    }
  }
  /// C(q, qdot) of the model's form (digest C2).
  const JMat& coriolis(const JVec& q, const JVec& qdot, const PVec& th) {
    if constexpr (N == kDynamicJoints) return teleop::coriolis(model_, data_, q, qdot, th);
    else {
      two_link::coriolis(q, qdot, th, model_.coriolis_form(), data_.C);
      return data_.C;
    }
  }
  /// G(q) (4.1).
  const JVec& gravity(const JVec& q, const PVec& th) {
    if constexpr (N == kDynamicJoints) return teleop::gravity(model_, data_, q, th);
    else {
      two_link::gravity(q, th, model_.g(), data_.G);
      return data_.G;
    }
  }
  /// D v: zero for the two-link arm.
  const JVec& damping(const JVec& v, const PVec& th) {
    if constexpr (N == kDynamicJoints) return teleop::damping(model_, data_, v, th);
    else {
      data_.damping.setZero();
      return data_.damping;
    }
  }
  /// M^-1 (tau - C qdot - D qdot - G), without G for the target model. The two-link arm (either N)
  /// keeps q and its trigonometry as the anchor of forward_dynamics_near.
  const JVec& forward_dynamics(const JVec& q, const JVec& qdot, const JVec& tau, const PVec& th,
                               bool with_gravity = true) {
    return forward(q, qdot, tau, th, with_gravity, /*near=*/false);
  }
  /// The same at a q near the last forward_dynamics call's (RK4's stages): the two-link arm takes the
  /// trigonometry from that call's by the angle sum (sincos_near.hpp; either N, so both instantiations
  /// agree bit for bit); the other models as forward_dynamics.
  const JVec& forward_dynamics_near(const JVec& q, const JVec& qdot, const JVec& tau, const PVec& th,
                                    bool with_gravity = true) {
    return forward(q, qdot, tau, th, with_gravity, /*near=*/true);
  }
  /// Y_b(q, qdot, v, a) (the two-link arm's base set is its whole theta: Y_b = Y).
  const YMat& base_regressor(const JVec& q, const JVec& qdot, const JVec& v, const JVec& a) {
    if constexpr (N == kDynamicJoints) return teleop::base_regressor(model_, data_, q, qdot, v, a);
    else {
      two_link::regressor(q, qdot, v, a, model_.g(), model_.coriolis_form(), data_.Y);
      return data_.Y;
    }
  }

 private:
  const JVec& forward(const JVec& q, const JVec& qdot, const JVec& tau, const PVec& th, bool with_gravity, bool near) {
    if constexpr (N == kDynamicJoints) {
      if (model_.kind() != ArmModelKind::kTwoLink)
        return teleop::forward_dynamics(model_, data_, q, qdot, tau, th, with_gravity);
    }
    two_link::Trig t;
    if (near) {
      t = two_link::Trig{with_gravity ? sincos_near(anchor_.q1, q(0)) : SinCos{}, sincos_near(anchor_.q2, q(1))};
    } else {
      anchor_ = Anchor{with_gravity ? sincos_anchor(q(0)) : kNoAnchor, sincos_anchor(q(1))};
      t = two_link::Trig{anchor_.q1.at, anchor_.q2.at};
    }
    two_link::forward(t, qdot, tau, th, model_.g(), with_gravity, data_.qddot);
    return data_.qddot;
  }

  // No anchor: NaN, so sincos_near falls back to sincos_of.
  static constexpr SinCosAnchor kNoAnchor{std::numeric_limits<double>::quiet_NaN(), SinCos{0.0, 0.0},
                                          std::numeric_limits<double>::quiet_NaN()};
  struct FixedData {  // N = 2: the results, fixed size
    explicit FixedData(const ArmModel&) {}
    JMat M, C;
    JVec G, damping, qddot;
    YMat Y;
  };
  ArmModel model_;
  std::conditional_t<N == kDynamicJoints, ArmData, FixedData> data_;
  struct Anchor {
    SinCosAnchor q1, q2;  // q1: kNoAnchor without gravity (not needed)
  };
  Anchor anchor_{kNoAnchor, kNoAnchor};  // the two-link arm: the last forward_dynamics call's q
};

}  // namespace teleop
