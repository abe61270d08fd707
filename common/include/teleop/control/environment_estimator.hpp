#pragma once
// Projected least-squares estimator of theta_ext = [B, K, C] (3.38 - 3.44, digest 7).
// Per joint j: Y_j = [qdot_s_j, q_s_j, 1], eps_j = Y_j^T theta_hat - tau_ext_j (3.41, 3.42).
// All n joints share theta_ext, so the per-joint terms are summed.
#include <Eigen/Eigenvalues>

#include "teleop/control/box_projection.hpp"
#include "teleop/control/options.hpp"
#include "teleop/types.hpp"

namespace teleop {

/// The estimator's constants (§4.4 values, digest C5 bounds), mapped from the config in system/.
struct EstimatorParams {
  double nu = 0.02, alpha = 0.1, beta_max = 5000.0, gamma0 = 100.0;
  EnvVec theta0{2.0, 50.0, 0.0};
  EnvVec min{0.0, 0.0, -10.0};
  EnvVec max{20.0, 200.0, 10.0};
  EstimatorSign sign = EstimatorSign::kResolved;
};

class EnvironmentEstimator {
 public:
  using GammaMat = Mat<kEnvParams, kEnvParams>;

  explicit EnvironmentEstimator(const EstimatorParams& p)
      : nu_(p.nu), alpha_(p.alpha), beta_max_(p.beta_max), sign_(p.sign == EstimatorSign::kResolved ? -1.0 : 1.0),
        theta_hat_(p.theta0), box_{p.min, p.max} {
    Gamma_ = GammaMat::Identity() * p.gamma0;
  }

  /// Regressor of joint j: Y_ext_j = [qdot_s_j, q_s_j, 1] (3.41).
  static EnvVec regressor(double q, double qdot) { return EnvVec(qdot, q, 1.0); }

  /// tau_ext_hat_j = Y_ext_j^T theta_hat (3.41), for the n joints of q.
  /// Any joint-vector type (joint_count.hpp): the result has q's type.
  template <class JV>
  JV torque_estimate(const JV& q, const JV& qdot) const {
    JV t(q.size());
    for (int j = 0; j < q.size(); ++j) t(j) = regressor(q(j), qdot(j)).dot(theta_hat_);
    return t;
  }

  /// One estimator period of length dt with the measured tau_ext (sensor or observer).
  /// Joints with in_contact(j) == false contribute nothing (optional contact boundary).
  template <class JV, class JM>
  void update(double dt, const JV& q, const JV& qdot, const JV& tau_ext, const JM& in_contact) {
    EnvVec s = EnvVec::Zero();
    GammaMat info = GammaMat::Zero();
    for (int j = 0; j < q.size(); ++j) {
      if (!in_contact(j)) continue;
      const EnvVec Y = regressor(q(j), qdot(j));
      const EnvVec GY = Gamma_ * Y;
      const double inv_norm = 1.0 / (1.0 + alpha_ * Y.dot(GY));  // one division per joint
      const double eps = Y.dot(theta_hat_) - tau_ext(j);          // (3.42)
      s += (sign_ * eps * inv_norm) * Y;                            // (3.44), sign per digest C4
      info.noalias() += (inv_norm * GY) * GY.transpose();          // Gamma Y Y^T Gamma / (1 + alpha Y^T Gamma Y)
    }
    // (3.38, 3.39): theta_hat_dot = Proj(Gamma s), then the discrete-time guard.
    theta_hat_ += dt * project_box<kEnvParams>(theta_hat_, Gamma_ * s, Gamma_, box_);
    clip_to_box<kEnvParams>(theta_hat_, box_);
    // (3.43): Gamma_dot = nu Gamma - info while lambda_max(Gamma) <= beta_max, else frozen.
    if (lambda_max_at_most(beta_max_)) {
      Gamma_ += dt * (nu_ * Gamma_ - info);
      Gamma_ = 0.5 * (Gamma_ + Gamma_.transpose()).eval();
    }
  }

  /// lambda_max(Gamma) <= bound. The eigenvalues only where Gershgorin's bound (the largest
  /// absolute row sum, >= lambda_max) does not already decide it, with a margin far above the
  /// eigensolver's rounding, so the answer is the eigensolver's.
  bool lambda_max_at_most(double bound) const {
    const double gershgorin = Gamma_.cwiseAbs().rowwise().sum().maxCoeff();
    if (gershgorin <= bound * (1.0 - 1e-9)) return true;
    return lambda_max() <= bound;
  }

  double lambda_max() const {
    Eigen::SelfAdjointEigenSolver<GammaMat> es;
    es.computeDirect(Gamma_, Eigen::EigenvaluesOnly);
    return es.eigenvalues().maxCoeff();
  }

  const EnvVec& theta_hat() const { return theta_hat_; }
  const GammaMat& Gamma() const { return Gamma_; }
  double beta_max() const { return beta_max_; }
  const ParamBox<kEnvParams>& box() const { return box_; }

 private:
  double nu_, alpha_, beta_max_, sign_;
  EnvVec theta_hat_;
  GammaMat Gamma_;
  ParamBox<kEnvParams> box_;
};

}  // namespace teleop
