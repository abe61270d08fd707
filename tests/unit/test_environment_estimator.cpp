// Projected least-squares estimator (3.38 - 3.44): convergence under persistent excitation,
// projection bounds, covariance bound, and the printed sign (digest C4) failing.
#include <gtest/gtest.h>

#include <cmath>

#include "teleop/control/environment_estimator.hpp"

using teleop::EnvironmentEstimator;
using teleop::EnvVec;
using teleop::EstimatorParams;
using Est = EnvironmentEstimator;
using J = teleop::Vec<2>;
using JMask = Eigen::Matrix<bool, 2, 1>;

namespace {
const EnvVec kTrue(4.5, 100.0, -0.2);
const JMask kAll = JMask::Constant(true);

// A persistently exciting slave motion: several frequencies per joint (3.45 holds).
void motion(double t, J& q, J& qdot) {
  const double a = 0.04;  // rad; the thesis's ~0.01 rad gives a time constant of ~50 s for K_hat
  q << a * std::sin(0.3 * M_PI * t) + 0.5 * a * std::sin(2.1 * t), 1.2 * a * std::sin(0.2 * M_PI * t + 1.0);
  qdot << a * 0.3 * M_PI * std::cos(0.3 * M_PI * t) + 0.5 * a * 2.1 * std::cos(2.1 * t),
      1.2 * a * 0.2 * M_PI * std::cos(0.2 * M_PI * t + 1.0);
}
J tau_of(const J& q, const J& qdot, const EnvVec& th) {
  return th(0) * qdot + th(1) * q + J::Constant(th(2));
}

template <class F>
void run(Est& est, double T, F&& on_step) {
  const double dt = 1e-3;
  J q, qdot;
  for (int k = 0; k < static_cast<int>(T / dt); ++k) {
    motion(k * dt, q, qdot);
    est.update(dt, q, qdot, tau_of(q, qdot, kTrue), kAll);
    on_step(est);
  }
}
}  // namespace

TEST(EnvironmentEstimator, ConvergesUnderPersistentExcitation) {
  EstimatorParams cfg;  // digest values: theta0 = [2, 50, 0], bounds [0,20] x [0,200] x [-10,10]
  Est est(cfg);
  const double e0 = (est.theta_hat() - kTrue).norm();
  run(est, 300.0, [](const Est&) {});
  const EnvVec err = est.theta_hat() - kTrue;
  EXPECT_LT(err.norm(), 1e-3 * e0);
  EXPECT_NEAR(est.theta_hat()(1), 100.0, 0.5);
}

TEST(EnvironmentEstimator, TorqueEstimateUsesRegressor) {
  EstimatorParams cfg;
  Est est(cfg);
  const J q(0.01, -0.02), qdot(0.3, 0.1);
  // (3.41): tau_ext_hat_j = [qdot_j, q_j, 1] . theta_hat with theta_hat(0) = [2, 50, 0]
  EXPECT_NEAR(est.torque_estimate(q, qdot)(0), 2 * 0.3 + 50 * 0.01, 1e-12);
  EXPECT_NEAR(est.torque_estimate(q, qdot)(1), 2 * 0.1 - 50 * 0.02, 1e-12);
}

TEST(EnvironmentEstimator, NeverLeavesItsBoxAndSettlesOnTheNearestFace) {
  EstimatorParams cfg;
  cfg.max = EnvVec(20.0, 80.0, 10.0);  // the true K = 100 lies outside: K_hat must stop at 80
  Est est(cfg);
  bool inside = true;
  run(est, 200.0, [&](const Est& e) { inside = inside && e.box().contains(e.theta_hat()); });
  EXPECT_TRUE(inside);
  EXPECT_DOUBLE_EQ(est.theta_hat()(1), 80.0);
}

TEST(EnvironmentEstimator, CovarianceStaysBoundedWithoutExcitation) {
  // No contact, no excitation: forgetting grows Gamma until lambda_max passes beta_max, then it freezes.
  EstimatorParams cfg;
  cfg.beta_max = 500.0;
  Est est(cfg);
  const double dt = 1e-3;
  for (int k = 0; k < 200000; ++k) est.update(dt, J::Zero(), J::Zero(), J::Zero(), JMask::Constant(false));
  EXPECT_GT(est.lambda_max(), cfg.beta_max);
  EXPECT_LT(est.lambda_max(), cfg.beta_max * (1 + cfg.nu * dt) + 1e-9);
}

TEST(EnvironmentEstimator, PrintedSignDrivesTheEstimateAway) {
  EstimatorParams cfg;
  cfg.sign = teleop::EstimatorSign::kPrinted;
  Est est(cfg);
  const double e0 = (est.theta_hat() - kTrue).norm();
  run(est, 100.0, [](const Est&) {});
  EXPECT_GT((est.theta_hat() - kTrue).norm(), e0);  // moves away from the truth, to a bound
  EXPECT_TRUE(est.box().contains(est.theta_hat()));
}

TEST(EnvironmentEstimator, JointsOutOfContactContributeNothing) {
  EstimatorParams cfg;
  Est a(cfg), b(cfg);
  const J q(0.01, 0.02), qdot(0.1, 0.2);
  JMask only_first;
  only_first << true, false;
  // b gets garbage on joint 2, which is out of contact: both estimators must agree.
  for (int k = 0; k < 1000; ++k) {
    a.update(1e-3, J(q(0), q(0)), J(qdot(0), qdot(0)), J(1.0, 1.0), JMask(only_first));
    b.update(1e-3, q, qdot, J(1.0, 123.0), only_first);
  }
  EXPECT_NEAR((a.theta_hat() - b.theta_hat()).norm(), 0.0, 1e-12);
}

TEST(EnvironmentEstimator, GershgorinShortcutGivesTheEigenvalueTestsAnswer) {
  // lambda_max_at_most(b) skips the eigensolver only where the row-sum bound decides; along an
  // excited run and a forgetting one, for bounds below, at and above lambda_max, it answers as
  // lambda_max() <= b does, and both outcomes occur.
  for (const bool excited : {true, false}) {
    EstimatorParams cfg;
    cfg.beta_max = 1e9;  // Gamma keeps its update: the test probes the bound, not the freeze
    Est est(cfg);
    int below = 0, above = 0;
    const double dt = 1e-3;
    J q, qdot;
    for (int k = 0; k < 20000; ++k) {
      motion(k * dt, q, qdot);
      if (excited) est.update(dt, q, qdot, tau_of(q, qdot, kTrue), kAll);
      else est.update(dt, J::Zero(), J::Zero(), J::Zero(), JMask::Constant(false));
      if (k % 97 != 0) continue;
      const double l = est.lambda_max();
      for (const double f : {0.5, 0.999999, 1.0, 1.000001, 1.2, 2.0, 3.5}) {
        const bool expected = l <= f * l;
        ASSERT_EQ(est.lambda_max_at_most(f * l), expected) << "lambda_max " << l << ", bound " << f * l;
        (expected ? below : above) += 1;
      }
    }
    EXPECT_GT(below, 0);
    EXPECT_GT(above, 0);
  }
}
