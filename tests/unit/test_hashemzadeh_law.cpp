// The adaptive controller of §6.2 (6.11)-(6.14) with the derived law theta_hat_dot = +Gamma Y^T eps:
// - the regressor identity for the error arguments: M edot + C e + G = Y(q, qdot, e, edot) theta (-Y_th of (3.10));
// - the closed-loop error equation M epsdot + C eps = -Y theta_tilde - tau_bar with the actuator
//   torque -u on the plant (6.10);
// - free motion without delay (tau_hum = tau_ext = 0, T = 0, Delta = 0): e_pm, e_ps -> 0 and the
//   Lyapunov function V = sum_i (1/2 eps_i^T M eps_i + 1/2 theta_tilde_i^T Gamma_i^-1 theta_tilde_i)
//   + 1/2 |q_m - q_s|^2 does not grow; with the adaptive sign flipped it grows;
// - the quotient of (6.13) is the printed one for |eps| >= eps_min and bounded below it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "teleop/control/hashemzadeh_law.hpp"
#include "arm_fixture.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/util/rk4.hpp"

#include "lyapunov_trace.hpp"

using namespace teleop;
using Law = HashemzadehLaw;
using J = Vec<2>;
using P = Vec<5>;

namespace {
const P kTrueTheta = ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5);

J random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> d(-scale, scale);
  return J(d(rng), d(rng));
}

Law::Params params(double gamma, double phi) {
  Law::Params p;
  p.K = J::Constant(3.0);        // 3 I (6.13)
  p.K_delta = J::Constant(3.0);
  p.gamma = P::Constant(gamma);
  p.boundary_layer = phi;
  return p;
}

struct HashemzadehTrace : test::LyapunovTrace {
  double e_end = INFINITY, eps_end = INFINITY;
};

// Master and slave of (6.10) in free motion with T = 0 and Delta = 0, each with its own law.
HashemzadehTrace free_motion(const Law::Params& pm, const Law::Params& ps, double T_end, double dt = 1e-3) {
  const test::ModelEval arm{ArmModel::two_link()};
  Law master(arm, pm, 0.8 * kTrueTheta), slave(arm, ps, 1.2 * kTrueTheta);
  Vec<4> xm, xs;
  xm << 0.3, -0.2, 0.0, 0.0;
  xs << -0.1, 0.4, 0.0, 0.0;
  HashemzadehTrace tr;
  const int n = static_cast<int>(T_end / dt);
  for (int k = 0; k < n; ++k) {
    const J qm = xm.head<2>(), qdm = xm.tail<2>(), qs = xs.head<2>(), qds = xs.tail<2>();
    // T = 0: e_pm = q_s - q_m, e_ps = q_m - q_s; edot_p = e_v exactly (6.12), (6.14).
    const Law::Errors em{qs - qm, qds - qdm, qds - qdm}, es{qm - qs, qdm - qds, qdm - qds};
    const J eps_m = qdm - em.e_p, eps_s = qds - es.e_p;
    const P tm = master.theta_hat() - kTrueTheta, ts = slave.theta_hat() - kTrueTheta;
    const double V = 0.5 * eps_m.dot(arm.inertia(qm, kTrueTheta) * eps_m) + 0.5 * tm.dot(tm.cwiseQuotient(pm.gamma)) +
                     0.5 * eps_s.dot(arm.inertia(qs, kTrueTheta) * eps_s) + 0.5 * ts.dot(ts.cwiseQuotient(ps.gamma)) +
                     0.5 * (qm - qs).squaredNorm();
    if (!tr.observe(V)) break;
    tr.e_end = (qm - qs).norm();
    tr.eps_end = std::max(eps_m.norm(), eps_s.norm());
    const J tau_m_act = -master.step(qm, qdm, em, dt).u;  // -tau_m (6.10), (6.11)
    const J tau_s_act = -slave.step(qs, qds, es, dt).u;   // tau_s = -u (6.11)
    auto plant = [&](const J& tau) {
      return [&arm, tau](double, const Vec<4>& s) {
        Vec<4> d;
        d << s.tail<2>(), arm.forward_dynamics(s.head<2>(), s.tail<2>(), tau, kTrueTheta);
        return d;
      };
    };
    xm = rk4_step(plant(tau_m_act), k * dt, xm, dt);
    xs = rk4_step(plant(tau_s_act), k * dt, xs, dt);
  }
  return tr;
}
}  // namespace

TEST(HashemzadehLaw, RegressorIdentityForTheErrorArguments) {
  std::mt19937 rng(7);
  for (const auto form : {CoriolisForm::kChristoffel, CoriolisForm::kPrinted}) {
    const test::ModelEval arm{ArmModel::two_link(9.81, form)};
    for (int i = 0; i < 200; ++i) {
      const J q = random_vec(rng, 3.0), qdot = random_vec(rng, 2.0);
      const J e = random_vec(rng, 3.0) - q, edot = random_vec(rng, 2.0) - qdot;  // q_r - q, qdot_r - qdot
      const J lhs = arm.inertia(q, kTrueTheta) * edot + arm.coriolis(q, qdot, kTrueTheta) * e + arm.gravity(q, kTrueTheta);
      EXPECT_NEAR((lhs - arm.regressor(q, qdot, e, edot) * kTrueTheta).norm(), 0.0, 1e-12);  // Y theta = M edot + C e + G
    }
  }
}

TEST(HashemzadehLaw, ClosedLoopErrorEquationHasTheDerivedSign) {
  // Plant M qddot + C qdot + G = -u (both sides of 6.10 in free motion). Then eps = qdot - e,
  // epsdot = qddot - edot, and M epsdot + C eps = -Y(q, qdot, e, edot) (theta_hat - theta) - tau_bar.
  std::mt19937 rng(11);
  const test::ModelEval arm{ArmModel::two_link()};
  for (int i = 0; i < 100; ++i) {
    Law law(arm, params(1e-12, 0.1), kTrueTheta + 0.3 * P::Ones());  // Gamma tiny: theta_hat fixed this step
    const J q = random_vec(rng, 2.0), qdot = random_vec(rng, 1.5);
    const J q_r = random_vec(rng, 2.0), qdot_r = random_vec(rng, 1.5);
    const Law::Errors e{q_r - q, qdot_r - qdot, qdot_r - qdot};
    const auto out = law.step(q, qdot, e, 1e-3);
    const J qddot = arm.forward_dynamics(q, qdot, -out.u, kTrueTheta);
    const J eps = qdot - e.e_p, epsdot = qddot - e.edot_p;
    const J lhs = arm.inertia(q, kTrueTheta) * epsdot + arm.coriolis(q, qdot, kTrueTheta) * eps;
    const J rhs = arm.regressor(q, qdot, e.e_p, e.edot_p) * (law.theta_hat() - kTrueTheta) - out.tau_bar;  // -Y_th = Y (3.10)
    EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-9);
    EXPECT_NEAR((out.eps - eps).norm(), 0.0, 1e-15);
  }
}

TEST(HashemzadehLaw, FreeMotionWithoutDelayConvergesAndTheLyapunovFunctionDoesNotGrow) {
  const HashemzadehTrace tr = free_motion(params(40.0, 0.05), params(60.0, 0.05), 20.0);
  ASSERT_TRUE(tr.finite);
  EXPECT_GT(tr.V0, 0.05);
  EXPECT_LE(tr.max_increase, 1e-6 * tr.V0);  // non-increasing up to O(dt^2) per step
  EXPECT_LT(tr.e_end, 1e-3);                   // e_pm = -e_ps = q_s - q_m -> 0
  EXPECT_LT(tr.eps_end, 1e-3);
}

TEST(HashemzadehLaw, FreeMotionWithSgnConvergesToTheChatteringBand) {
  // sgn(eps) at 1 kHz: eps chatters at about K_Delta dt |M^-1| ~ 0.04 rad/s; V stays below V(0).
  const HashemzadehTrace tr = free_motion(params(40.0, 0.0), params(60.0, 0.0), 20.0);
  ASSERT_TRUE(tr.finite);
  EXPECT_LE(tr.V_max, tr.V0 * (1 + 1e-9));
  EXPECT_LT(tr.e_end, 0.01);
}

TEST(HashemzadehLaw, FlippedAdaptiveSignMakesTheLyapunovFunctionGrow) {
  auto pm = params(40.0, 0.05), ps = params(60.0, 0.05);
  pm.flipped_sign = ps.flipped_sign = true;
  const HashemzadehTrace tr = free_motion(pm, ps, 5.0);
  EXPECT_TRUE(!tr.finite || tr.V_max > 10.0 * tr.V0);
}

TEST(HashemzadehLaw, QuotientIsThePrintedOneOutsideTheFloorAndBoundedInside) {
  const test::ModelEval arm{ArmModel::two_link()};
  auto p = params(40.0, 0.0);
  p.eps_min = 0.05;
  const Law law(arm, p, kTrueTheta);
  const Law::Errors e{J(0.3, -0.1), J(0.5, 0.2), J(0.4, 0.3)};
  const double num = e.e_v.dot(e.e_p + e.edot_p - e.e_v);
  const J base = -0.5 * e.edot_p - 0.5 * e.e_v;
  // |eps| >= eps_min: exactly the printed (6.13) term.
  for (double r : {0.05, 0.1, 1.0}) {
    const J eps = r * J(0.6, 0.8);
    EXPECT_NEAR((law.coupling_terms(eps, e) - (base - num / (2.0 * r * r) * eps)).norm(), 0.0, 1e-12);
  }
  // |eps| -> 0: bounded by |num| / (2 eps_min), continuous at the floor, zero quotient at eps = 0.
  double worst = 0.0;
  for (double r = 1e-9; r < 0.05; r *= 1.5) worst = std::max(worst, (law.coupling_terms(r * J(0.6, 0.8), e) - base).norm());
  EXPECT_LE(worst, std::abs(num) / (2.0 * 0.05) + 1e-12);
  EXPECT_NEAR((law.coupling_terms(J::Zero(), e) - base).norm(), 0.0, 1e-15);
  const J below = law.coupling_terms((0.05 - 1e-9) * J(0.6, 0.8), e), at = law.coupling_terms(0.05 * J(0.6, 0.8), e);
  EXPECT_NEAR((below - at).norm(), 0.0, 1e-6);
}

TEST(HashemzadehLaw, RejectsANonPositiveFloor) {
  const test::ModelEval arm{ArmModel::two_link()};
  auto p = params(40.0, 0.0);
  p.eps_min = 0.0;
  EXPECT_THROW(Law(arm, p, kTrueTheta), std::invalid_argument);
}
