// The gain procedure of tools/arm_gains (docs/arms/panda.md): its numbers follow from the model as
// stated (K2 = M_jj(q0) / tau_v, K_d = 5/3 of the disturbance bound, the operator amplitude of the
// linearised joint against the foam, RK4's bound on the environment), and on the Panda its gains
// make the adaptive robust law (3.28) track the nominal motion under the design's disturbance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "arm_fixture.hpp"
#include "chain_test_util.hpp"
#include "gains.hpp"
#include "teleop/control/adaptive_robust_law.hpp"
#include "teleop/util/rk4.hpp"

namespace teleop {
namespace {

// The thesis's arm (4.3) and a design at q0 = [0, q2].
const ArmModel kTwoLink = ArmModel::two_link();
using teleop::test::kTwoLinkTheta;
gains::Design two_link_design(double q2) {
  gains::Design d;
  d.q0 = JointVec::Zero(2);
  d.q0(1) = q2;
  return d;
}

TEST(ArmGains, NumbersFollowFromTheModelAsStated) {
  const ArmModel& arm = kTwoLink;
  const ParamVec& th = kTwoLinkTheta;
  gains::Design d = two_link_design(0.7);
  d.tau_v = 0.5;
  d.disturbance = 3.0;
  const gains::Result r = gains::compute(arm, th, d, gains::Environment{4.5, 100.0, 1e-3});
  ArmData data(arm);
  const JointMat M = inertia(arm, data, d.q0, th);
  const double w = 2 * M_PI / d.period;
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(r.joints[j].K2, M(j, j) / 0.5, 1e-12);
    EXPECT_NEAR(r.joints[j].Kd, 5.0, 1e-12);  // 5 : 3 of |Delta| = 3, the thesis's K_d (4.4)
    EXPECT_FALSE(r.joints[j].kd_limited);     // 5 dt / M_jj below kChatter for the thesis's arm
    const double re = 100.0 - M(j, j) * w * w, im = 4.5 * w;
    EXPECT_NEAR(r.joints[j].operator_amplitude, d.amplitude * std::sqrt(re * re + im * im), 1e-9);
    EXPECT_FALSE(r.joints[j].stiff);
  }
  EXPECT_EQ(r.gamma.size(), 5u);
  for (const auto& j : gains::compute(ArmModel::chain(chain_test::panda()), chain_test::panda().pi,
                                      [] { gains::Design p; p.q0 = JointVec::Zero(7); p.disturbance = 1.0; return p; }(),
                                      gains::Environment{})
                           .joints)
    EXPECT_LE(j.Kd * 1e-3 / j.M_jj_min, gains::kChatter * (1 + 1e-12));  // the Panda's wrist is chatter-limited
  EXPECT_DOUBLE_EQ(r.env_scale, 1.0);
  // A stiff environment: flagged, and the recommended scaling passes at the bound.
  const gains::Result s = gains::compute(arm, th, d, gains::Environment{4.5, 1e7, 1e-3});
  EXPECT_TRUE(s.joints[1].stiff);
  ASSERT_LT(s.env_scale, 1.0);
  const gains::Result t = gains::compute(arm, th, d, gains::Environment{4.5 * s.env_scale, 1e7 * s.env_scale, 1e-3});
  for (const auto& g : t.joints) EXPECT_LE(g.lambda_dt, gains::kRk4Bound * (1 + 1e-9));
  EXPECT_GT(t.joints[1].lambda_dt, 0.99 * gains::kRk4Bound);
  // The update bound is linear in the scale: the recommended scale puts it at kAdaptStep.
  d.gamma_scale = r.gamma_scale_for_bound;
  EXPECT_NEAR(gains::compute(arm, th, d, gains::Environment{}).adapt_step, gains::kAdaptStep, 1e-9);
}

// The coupled switching step (rule 3b): at rest (amplitude 0) it is dt |M^-1(q0)| K_d for the final
// K_d, never below the per-joint dt K_d,j / M_jj of rule 3a ((M^-1)_jj >= 1 / M_jj for any SPD M),
// and never above kChatterCoupled. The thesis's arm keeps its K_d = 5; on the Panda the rule lowers
// K_d only as far as needed (a row ends at the bound) and never raises it.
TEST(ArmGains, CoupledSwitchingStepIsBoundedAndAtLeastThePerJointOne) {
  const ArmModel& arm = kTwoLink;
  const ParamVec& th = kTwoLinkTheta;
  gains::Design d = two_link_design(0.3);
  d.amplitude = 0.0;
  d.disturbance = 3.0;
  const gains::Environment env{4.5, 100.0, 1e-3};
  const gains::Result r = gains::compute(arm, th, d, env);
  ArmData data(arm);
  const Eigen::Matrix2d M = inertia(arm, data, d.q0, th);
  const Eigen::Matrix2d Mi = M.inverse();
  for (int j = 0; j < 2; ++j) {
    const double direct = env.dt * (std::abs(Mi(j, 0)) * r.joints[0].Kd + std::abs(Mi(j, 1)) * r.joints[1].Kd);
    EXPECT_NEAR(r.joints[j].switch_step, direct, 1e-12);
    EXPECT_GE(r.joints[j].switch_step, env.dt * r.joints[j].Kd / M(j, j));
    EXPECT_LE(r.joints[j].switch_step, gains::kChatterCoupled * (1 + 1e-9));
    EXPECT_NEAR(r.joints[j].Kd, 5.0, 1e-12);  // the thesis's K_d passes both bounds
    EXPECT_FALSE(r.joints[j].kd_coupled);
  }
  gains::Design p;
  p.q0 = JointVec::Zero(7);
  p.q0(3) = -0.3;
  p.disturbance = 1.0;
  p.amplitude = 0.05;
  const gains::Result pr = gains::compute(ArmModel::chain(chain_test::panda()), chain_test::panda().pi, p, env);
  double largest = 0.0;
  bool lowered = false;
  for (const auto& j : pr.joints) {
    EXPECT_LE(j.switch_step, gains::kChatterCoupled * (1 + 1e-9));
    EXPECT_LE(j.Kd, 5.0 / 3.0 * p.disturbance + 1e-12);
    largest = std::max(largest, j.switch_step);
    lowered = lowered || j.kd_coupled;
  }
  EXPECT_TRUE(lowered);  // near q = 0 the Panda's joints 1, 3, 5, 7 couple strongly
  EXPECT_NEAR(largest, gains::kChatterCoupled, 1e-6 * gains::kChatterCoupled);
}

// Rule 8: at rest (amplitude 0) the budget is |K q0_j + C| + K_d,j + |G_j(q0)|, and the motion only adds.
TEST(ArmGains, TorqueBudgetIsTheFoamTheSwitchingTermAndTheWeight) {
  gains::Design d = two_link_design(0.4);
  d.q0(0) = -0.2;
  d.amplitude = 0.0;
  const gains::Environment env{4.5, 100.0, 1e-3, -0.2};
  const gains::Result r = gains::compute(kTwoLink, kTwoLinkTheta, d, env);
  const std::vector<double> rest = gains::torque_budget(kTwoLink, kTwoLinkTheta, d, env, r.joints);
  ArmData data(kTwoLink);
  const JointVec G = gravity(kTwoLink, data, d.q0, kTwoLinkTheta);
  d.amplitude = 0.05;
  const std::vector<double> moving = gains::torque_budget(kTwoLink, kTwoLinkTheta, d, env, r.joints);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(rest[j], std::abs(env.K * d.q0(j) + env.C) + r.joints[j].Kd + std::abs(G(j)), 1e-12);
    EXPECT_GE(moving[j], rest[j]);
  }
}

// Rule 7: the fitted theta_ext_hat(0) predicts the slave's measured torque at rest at q0 on every
// joint (so the estimator starts with no error, (3.41) with eps_j = 0), the hold equals that torque,
// and the prior's imbalance is the hold minus the prior's prediction; with all q0_j equal only C is
// identifiable and K keeps the prior.
TEST(ArmGains, StartFitPredictsTheRestTorqueAndHoldsTheTarget) {
  const ArmModel& arm = kTwoLink;
  const ParamVec& th = kTwoLinkTheta;
  gains::Design d = two_link_design(-0.3);
  d.q0(0) = 0.1;
  const gains::Environment env{4.5, 100.0, 1e-3, -0.2};
  const gains::Result r = gains::compute(arm, th, d, env);
  const gains::Start s = gains::start(d.q0, env, 2.0, 50.0, 0.0, r.joints);
  EXPECT_TRUE(s.K_fitted);
  EXPECT_EQ(s.B0, 2.0);  // unobservable at rest: the prior
  for (int j = 0; j < 2; ++j) {
    const double measured = env.K * d.q0(j) + env.C;  // tau_ext_j at rest (2.7)
    EXPECT_NEAR(s.K0 * d.q0(j) + s.C0 - measured, 0.0, 1e-12);
    EXPECT_NEAR(s.hold[j], measured, 1e-12);
    EXPECT_NEAR(s.prior_imbalance[j], measured - 50.0 * d.q0(j), 1e-12);
    EXPECT_NEAR(s.prior_accel[j] * r.joints[j].M_jj, s.prior_imbalance[j], 1e-12);
  }
  d.q0 = JointVec::Constant(2, 0.2);  // K q0 + C is one number: K stays the prior, C absorbs the rest
  const gains::Start e = gains::start(d.q0, env, 2.0, 50.0, 0.0, gains::compute(arm, th, d, env).joints);
  EXPECT_FALSE(e.K_fitted);
  EXPECT_EQ(e.K0, 50.0);
  EXPECT_NEAR(e.K0 * 0.2 + e.C0, env.K * 0.2 + env.C, 1e-12);
  EXPECT_NEAR(e.prior_imbalance[0], env.K * 0.2 + env.C - 50.0 * 0.2, 1e-12);
}

TEST(ArmGains, PandaGainsTrackTheNominalMotionUnderTheDesignDisturbance) {
  const SerialChain chain = chain_test::panda();
  const ArmModel panda = ArmModel::chain(chain);
  const int n = panda.joints();
  gains::Design d;  // the numbers of config/panda_sine.yaml
  d.q0 = JointVec::Zero(n);
  d.q0(3) = -0.3;
  d.q0(5) = 0.05;
  d.tau_v = 0.1;
  d.disturbance = 1.0;
  d.amplitude = 0.05;
  d.period = 20.0;
  const gains::Environment env{4.5, 100.0, 1e-3};
  d.gamma_scale = gains::compute(panda, chain.pi, d, env).gamma_scale_for_bound;
  const gains::Result r = gains::compute(panda, chain.pi, d, env);
  EXPECT_NEAR(r.adapt_step, gains::kAdaptStep, 1e-9);
  AdaptiveRobustLaw::Gains g;
  g.K2.resize(n);
  g.Kd.resize(n);
  JointVec K1(n);
  for (int j = 0; j < n; ++j) {
    K1(j) = r.joints[j].K1;
    g.K2(j) = r.joints[j].K2;
    g.Kd(j) = r.joints[j].Kd;
  }
  g.gamma.resize(panda.base_params());
  for (int k = 0; k < panda.base_params(); ++k) g.gamma(k) = r.gamma[k];
  const ParamVec th_b = panda.base().reduce(chain.pi);
  AdaptiveRobustLaw law(panda, g, ParamVec(0.8 * th_b));  // a 20 % wrong estimate
  ArmData data(panda);
  const double dt = env.dt, w = 2 * M_PI / d.period;
  JointStateVec x = JointStateVec::Zero(2 * n);
  x.head(n) = d.q0;
  double e_late = 0.0;
  const int steps = 20000;  // one period of the operator's sine
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const JointVec q = x.head(n), qdot = x.tail(n);
    const JointVec q_d = d.q0 + JointVec::Constant(n, d.amplitude * std::sin(w * t));
    const JointVec qd_d = JointVec::Constant(n, d.amplitude * w * std::cos(w * t));
    const JointVec qdd_d = JointVec::Constant(n, -d.amplitude * w * w * std::sin(w * t));
    const JointVec e = q - q_d;
    if (k > steps / 2) e_late = std::max(e_late, e.cwiseAbs().maxCoeff());
    const JointVec qdot_o = qd_d - K1.cwiseProduct(e), qddot_o = qdd_d - K1.cwiseProduct(qdot - qd_d);  // (3.23, 3.24)
    JointVec Delta(n);  // the largest disturbance the procedure's K_d covers: 3/5 of it per joint (4.4)
    for (int j = 0; j < n; ++j) Delta(j) = 0.6 * g.Kd(j) * std::sin(4 * M_PI * t / 3);
    const JointVec tau = -law.step(q, qdot, qdot_o, qddot_o, dt).u + Delta;
    auto f = [&](double, const JointStateVec& s) {
      JointStateVec ds(2 * n);
      ds << s.tail(n), forward_dynamics(panda, data, s.head(n), s.tail(n), tau, chain.pi);
      return ds;
    };
    x = rk4_step(f, t, x, dt);
    ASSERT_TRUE(x.allFinite()) << "diverged at t = " << t;
  }
  std::printf("[ Panda, arm_gains' gains ] max |q - q_d| over the second half of the period: %.2e rad\n", e_late);
  // Measured 3.3e-2 rad (the wrist, joints 5-7): stable, but not yet the ripple of the two-link arm;
  // the bound is the 0.05 rad target amplitude (docs/arms/panda.md, "open").
  EXPECT_LT(e_late, d.amplitude);
}

}  // namespace
}  // namespace teleop
