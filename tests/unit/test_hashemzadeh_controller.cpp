// HashemzadehMaster / HashemzadehSlave (§6.2) against two SimulatedArms, the loop closed here with a
// pure delay of D periods each way (a std::deque): free-motion synchronisation with and without
// delay, what each side sends (link_sample.hpp), the telemetry columns, the checks on a bad
// received sample, and tau_fb at a static contact equilibrium.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "arm_fixture.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/system/hashemzadeh_controller.hpp"
#include "teleop/util/array_eigen.hpp"
#include "unit_shared.hpp"

using namespace teleop;
using J = Vec<2>;

namespace {
using teleop::test::kDt;
using teleop::test::kTwoLinkJoints;
using teleop::test::kTwoLinkParams;

ExperimentConfig free_motion_config() {
  ExperimentConfig c;
  c.controller.type = ControllerType::kHashemzadeh;
  c.controller.hashemzadeh.boundary_layer = 0.05;
  c.human.kind = HumanInputConfig::Kind::kZero;
  c.environment.B = c.environment.K = c.environment.C = 0.0;
  c.disturbance.amplitude = {0.0, 0.0};
  c.master.q0 = {0.3, -0.2};
  c.slave.q0 = {-0.1, 0.4};
  return c;
}

struct Loop {
  explicit Loop(const ExperimentConfig& c)
      : cfg(c),
        master_arm(SimulatedArm::make_master(c)),
        slave_arm(SimulatedArm::make_slave(c)),
        master(c, kDt),
        slave(c, kDt),
        sup_m(10, TelemetrySide::kMaster, kDt, kTwoLinkJoints, kTwoLinkParams),
        sup_s(10, TelemetrySide::kSlave, kDt, kTwoLinkJoints, kTwoLinkParams) {}

  // n periods with a delay of d periods each way (d >= 1: the sample of the previous period at least).
  void run(int n, int d) {
    for (int k = 0; k < n; ++k, ++tick) {
      const double t = tick * kDt;
      ms = master_arm->read();
      ss = slave_arm->read();
      TickChecks cm(sup_m, t, 1000.0), cs(sup_s, t, 1000.0);
      const BackwardSample* brx = static_cast<int>(bwd.size()) >= d ? &bwd.front() : nullptr;
      if (brx) b_used = *brx;
      const ForwardSample* frx = static_cast<int>(fwd.size()) >= d ? &fwd.front() : nullptr;
      tau_m_act = master.step(ms, brx, cm, rec_m);
      tau_s_act = slave.step(ss, frx, cs, rec_s);
      ForwardSample f(kTwoLinkJoints);
      f.q = ms.q;
      master.fill(ms, f);
      BackwardSample b(kTwoLinkJoints);
      slave.fill(ss, b);
      if (static_cast<int>(fwd.size()) >= d) fwd.pop_front();
      if (static_cast<int>(bwd.size()) >= d) bwd.pop_front();
      fwd.push_back(f);
      bwd.push_back(b);
      master_arm->write(tau_m_act);
      slave_arm->write(tau_s_act);
      master_arm->advance(kDt);
      slave_arm->advance(kDt);
    }
  }

  ExperimentConfig cfg;
  std::unique_ptr<SimulatedArm> master_arm, slave_arm;
  HashemzadehMaster master;
  HashemzadehSlave slave;
  SafetySupervisor sup_m, sup_s;
  std::deque<ForwardSample> fwd;
  std::deque<BackwardSample> bwd;
  TelemetryRecord rec_m{kTwoLinkJoints, kTwoLinkParams}, rec_s{kTwoLinkJoints, kTwoLinkParams};
  BackwardSample b_used;  // the backward sample the master used in the last period
  ArmState ms, ss;
  J tau_m_act = J::Zero(), tau_s_act = J::Zero();
  long tick = 0;
};
}  // namespace

TEST(HashemzadehController, FreeMotionWithoutDelaySynchronises) {
  Loop l(free_motion_config());
  l.run(20000, 1);
  EXPECT_FALSE(l.sup_m.faulted());
  EXPECT_FALSE(l.sup_s.faulted());
  EXPECT_LT((l.ms.q - l.ss.q).norm(), 1e-3);
  EXPECT_LT(l.ms.qdot.norm() + l.ss.qdot.norm(), 1e-3);
}

TEST(HashemzadehController, FreeMotionWithAConstantDelaySynchronises) {
  Loop l(free_motion_config());
  l.run(30000, 300);  // T1 = T2 = 0.3 s
  EXPECT_FALSE(l.sup_m.faulted());
  EXPECT_FALSE(l.sup_s.faulted());
  EXPECT_LT((l.ms.q - l.ss.q).norm(), 1e-2);
}

TEST(HashemzadehController, SendsPositionAndVelocityBothWaysAndNothingElse) {
  Loop l(free_motion_config());
  l.run(500, 1);
  const ForwardSample& f = l.fwd.back();
  const BackwardSample& b = l.bwd.back();
  EXPECT_EQ(f.qdot, l.ms.qdot);  // (6.14); f.q is the core's
  EXPECT_TRUE(f.w.isZero() && f.energy.isZero());
  EXPECT_EQ(b.q, l.ss.q);
  EXPECT_EQ(b.qdot, l.ss.qdot);
  EXPECT_TRUE(b.theta_ext.isZero() && b.w.isZero() && b.effort.isZero() && b.energy.isZero());
  EXPECT_GT(b.qdot.norm(), 0.0);
}

TEST(HashemzadehController, TelemetryColumnsOfTheScheme) {
  Loop l(free_motion_config());
  l.run(100, 1);
  // q_d is the master's reference q_s(t - T2), e_pm = q_m - q_d; no environment estimate exists.
  EXPECT_DOUBLE_EQ(l.rec_m.q_d[0], l.b_used.q(0));
  EXPECT_NE(l.rec_m.q_d[0], l.cfg.slave.q0[0]);
  EXPECT_DOUBLE_EQ(l.rec_m.e_pm[1], l.ms.q(1) - l.rec_m.q_d[1]);
  EXPECT_TRUE(std::isnan(l.rec_m.theta_ext_rx[0]));
  EXPECT_TRUE(std::isnan(l.rec_s.theta_ext_hat[2]) && std::isnan(l.rec_s.tau_ext_hat[0]));
  EXPECT_DOUBLE_EQ(l.rec_m.theta_m_hat[4], l.master.theta_m_hat()(4));
  EXPECT_DOUBLE_EQ(l.rec_s.theta_s_hat[0], l.slave.theta_s_hat()(0));
  EXPECT_DOUBLE_EQ(l.rec_m.tau_fb[1], l.master.tau_fb()(1));
}

TEST(HashemzadehController, BeforeTheFirstSampleEachSideTracksTheOthersConfiguredStart) {
  auto c = free_motion_config();
  HashemzadehMaster m(c, kDt);
  SafetySupervisor s(10, TelemetrySide::kMaster, kDt, kTwoLinkJoints, kTwoLinkParams);
  TickChecks checks(s, 0.0, 1000.0);
  TelemetryRecord rec(kTwoLinkJoints, kTwoLinkParams);
  ArmState a(kTwoLinkJoints);
  a.q = to_joint_vec(c.master.q0);
  m.step(a, nullptr, checks, rec);
  EXPECT_DOUBLE_EQ(rec.q_d[0], c.slave.q0[0]);
  EXPECT_DOUBLE_EQ(rec.q_d[1], c.slave.q0[1]);
}

TEST(HashemzadehController, AComputedValueAboveTheBoundLatchesAFaultAndGivesZeroTorque) {
  auto c = free_motion_config();
  HashemzadehSlave sl(c, kDt);
  SafetySupervisor s(10, TelemetrySide::kSlave, kDt, kTwoLinkJoints, kTwoLinkParams);
  TickChecks checks(s, 0.5, 1000.0);
  TelemetryRecord rec(kTwoLinkJoints, kTwoLinkParams);
  ArmState a(kTwoLinkJoints);
  ForwardSample rx(kTwoLinkJoints);
  rx.q = J(0.1, 0.1);
  rx.qdot = J(900.0, 0.0);  // below the bound 1000 (the core passes it), M_hat edot_p in tau_s is not
  const J tau = sl.step(a, &rx, checks, rec);
  EXPECT_TRUE(s.faulted());
  EXPECT_NE(s.fault().find("tau_s"), std::string::npos) << s.fault();
  EXPECT_TRUE(tau.isZero());
}

TEST(HashemzadehController, HoldFreezesTheEstimateAndGravityHatUsesTheLastGoodOne) {
  auto c = free_motion_config();
  c.slave.theta_hat0_set = true;
  c.slave.theta_hat0 = {1.0, 0.1, 0.1, 0.2, 2.0};
  HashemzadehSlave sl(c, kDt);
  TelemetryRecord rec(kTwoLinkJoints, kTwoLinkParams);
  ArmState a(kTwoLinkJoints);
  a.q = J(0.2, -0.3);
  a.qdot = J(0.5, 0.1);
  const auto before = sl.theta_s_hat();
  sl.hold_step(a, a.q, rec);
  EXPECT_EQ(sl.theta_s_hat(), before);
  const test::ModelEval arm{ArmModel::two_link(c.arm.g, c.arm.coriolis)};
  EXPECT_NEAR((sl.gravity_hat(a.q) - arm.gravity(a.q, to_param_vec(c.slave.theta_hat0))).norm(), 0.0, 1e-12);
  BackwardSample b(kTwoLinkJoints);
  sl.fill(a, b);
  EXPECT_EQ(b.q, a.q);
}

TEST(HashemzadehController, AtRestTheAdaptationAbsorbsTheInteractionTorquesIntoTheGravityEstimates) {
  // At rest Y(q, 0, e, 0) has only the gravity columns th4, th5 (rank 2 unless cos q1 or cos(q1 + q2)
  // is 0), so a constant theta_hat needs Y^T eps = 0, i.e. eps = 0 and e_p = 0: the arms synchronise,
  // and (6.10) at rest gives g_hat_m - G = -tau_hum, g_hat_s - G = tau_ext, tau_fb = tau_m + G = tau_hum.
  auto c = free_motion_config();
  c.human.kind = HumanInputConfig::Kind::kStep;
  c.human.amplitude = {1.0, 0.5};
  c.human.step_time_s = {0.0, 0.0};
  c.environment.K = 100.0;
  c.environment.B = 4.5;
  c.environment.C = -0.2;
  c.master.q0 = c.slave.q0 = {0.0, 0.0};
  Loop l(c);
  l.run(30000, 200);  // T1 = T2 = 0.2 s
  ASSERT_FALSE(l.sup_m.faulted() || l.sup_s.faulted());
  EXPECT_LT(l.ms.qdot.norm() + l.ss.qdot.norm(), 1e-4);
  EXPECT_LT((l.ms.q - l.ss.q).norm(), 1e-4);
  const test::ModelEval arm{ArmModel::two_link(c.arm.g, c.arm.coriolis)};
  const auto theta = arm_theta(c.arm);
  const J tau_hum(1.0, 0.5);
  EXPECT_LT((arm.gravity(l.ms.q, l.master.theta_m_hat()) - arm.gravity(l.ms.q, theta) + tau_hum).norm(), 1e-3);
  EXPECT_LT((arm.gravity(l.ss.q, l.slave.theta_s_hat()) - arm.gravity(l.ss.q, theta) - l.ss.tau_interaction).norm(), 1e-3);
  EXPECT_LT((l.master.tau_fb() - tau_hum).norm(), 1e-3);
}

TEST(HashemzadehController, EdotPFromTheReceivedVelocityIsExactForAConstantDelay) {
  // Remote q_r(t) and local q(t) smooth, T constant: d/dt [q_r(t - T) - q(t)] = qdot_r(t - T) - qdot(t).
  const double T = 0.7, h = 1e-6;
  auto q_r = [](double t) { return J(std::sin(1.3 * t), 0.4 * std::cos(0.7 * t)); };
  auto qdot_r = [](double t) { return J(1.3 * std::cos(1.3 * t), -0.28 * std::sin(0.7 * t)); };
  auto local = [](double t) {
    ArmState a(kTwoLinkJoints);
    a.q = J(0.2 * t * t, std::sin(2.0 * t));
    a.qdot = J(0.4 * t, 2.0 * std::cos(2.0 * t));
    return a;
  };
  for (double t : {1.0, 2.5, 4.0}) {
    const auto e0 = hashemzadeh_errors(local(t - h), q_r(t - h - T), qdot_r(t - h - T));
    const auto e1 = hashemzadeh_errors(local(t + h), q_r(t + h - T), qdot_r(t + h - T));
    const auto e = hashemzadeh_errors(local(t), q_r(t - T), qdot_r(t - T));
    EXPECT_NEAR(((e1.e_p - e0.e_p) / (2 * h) - e.edot_p).norm(), 0.0, 1e-6);
    EXPECT_EQ(e.e_v, e.edot_p);
  }
}
