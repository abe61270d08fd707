#pragma once
// Projection of an adaptation direction onto a box of parameter bounds (3.39), in the Gamma metric:
// the full metric for the 3-parameter environment estimator, the diagonal one for the arm laws
// (Gamma diagonal, P up to kMaxArmParams: no P x P matrix).
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "teleop/types.hpp"

namespace teleop {

/// Box [lo, hi] for a P-vector of parameter estimates.
template <int P>
struct ParamBox {
  Eigen::Matrix<double, P, 1> lo, hi;
  bool contains(const Eigen::Matrix<double, P, 1>& x) const {
    return ((x - lo).array() >= 0.0).all() && ((hi - x).array() >= 0.0).all();
  }
};

/// Box [lo, hi] for an arm's parameter estimate (length P of the model).
struct ArmParamBox {
  ParamVec lo, hi;
  bool contains(const ParamVec& x) const {
    return ((x - lo).array() >= 0.0).all() && ((hi - x).array() >= 0.0).all();
  }
};

/// Proj(zeta) of (3.39) on a box: at faces where theta_hat is on the boundary and zeta points
/// outward, remove the outward components in the Gamma metric:
///   zeta - Gamma N (N^T Gamma N)^-1 N^T zeta,
/// with N the outward normals of the active faces. The active set grows until the result points
/// inward or along every active face, so each constrained component of the result is <= 0 outward.
template <int P>
Eigen::Matrix<double, P, 1> project_box(const Eigen::Matrix<double, P, 1>& theta_hat,
                                        const Eigen::Matrix<double, P, 1>& zeta,
                                        const Eigen::Matrix<double, P, P>& Gamma,
                                        const ParamBox<P>& box) {
  using Vec = Eigen::Matrix<double, P, 1>;
  // outward[i]: +1 at the upper face, -1 at the lower face, 0 inside.
  Vec outward = Vec::Zero();
  for (int i = 0; i < P; ++i) {
    if (theta_hat(i) >= box.hi(i)) outward(i) = 1.0;
    else if (theta_hat(i) <= box.lo(i)) outward(i) = -1.0;
  }
  if ((outward.array() == 0.0).all()) return zeta;  // inside the box: no active face (the loop's first pass)
  Eigen::Matrix<bool, P, 1> active = Eigen::Matrix<bool, P, 1>::Constant(false);
  Vec result = zeta;
  for (int iter = 0; iter <= P; ++iter) {
    bool grew = false;
    for (int i = 0; i < P; ++i) {
      if (!active(i) && outward(i) != 0.0 && outward(i) * result(i) > 0.0) {
        active(i) = true;
        grew = true;
      }
    }
    if (!grew) break;
    // Solve with the active sub-block of Gamma: the components on active faces become zero.
    Eigen::Matrix<double, P, P> S = Eigen::Matrix<double, P, P>::Identity();
    Vec rhs = Vec::Zero();
    for (int i = 0; i < P; ++i) {
      if (!active(i)) continue;
      for (int j = 0; j < P; ++j) S(i, j) = active(j) ? Gamma(i, j) : (i == j ? 1.0 : 0.0);
      rhs(i) = zeta(i);
    }
    const Vec lambda = S.ldlt().solve(rhs);  // (N^T Gamma N)^-1 N^T zeta on the active set
    Vec lam_active = Vec::Zero();
    for (int i = 0; i < P; ++i) lam_active(i) = active(i) ? lambda(i) : 0.0;
    result = zeta - Gamma * lam_active;
  }
  return result;
}

/// Proj(zeta) of (3.39) for a diagonal Gamma: Gamma N (N^T Gamma N)^-1 N^T zeta is then the
/// outward component itself, so each component on an active face that points outward becomes 0
/// and the others are unchanged (one pass; no active-set iteration, no P x P matrix). In place;
/// any parameter-vector type (fixed P for the two-link arm, ParamVec otherwise).
template <class PV>
void project_box_diagonal(const PV& theta_hat, PV& zeta, const PV& lo, const PV& hi) {
  for (int i = 0; i < zeta.size(); ++i) {
    const bool up = theta_hat(i) >= hi(i) && zeta(i) > 0.0;
    const bool down = theta_hat(i) <= lo(i) && zeta(i) < 0.0;
    if (up || down) zeta(i) = 0.0;
  }
}
inline void project_box_diagonal(const ParamVec& theta_hat, ParamVec& zeta, const ArmParamBox& box) {
  project_box_diagonal(theta_hat, zeta, box.lo, box.hi);
}

/// Discrete-time guard: clip into the box.
template <int P>
void clip_to_box(Eigen::Matrix<double, P, 1>& theta_hat, const ParamBox<P>& box) {
  theta_hat = theta_hat.cwiseMax(box.lo).cwiseMin(box.hi);
}
template <class PV>
void clip_to_box(PV& theta_hat, const PV& lo, const PV& hi) {
  theta_hat = theta_hat.cwiseMax(lo).cwiseMin(hi);
}
inline void clip_to_box(ParamVec& theta_hat, const ArmParamBox& box) { clip_to_box(theta_hat, box.lo, box.hi); }

}  // namespace teleop
