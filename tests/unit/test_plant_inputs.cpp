// Human operator inputs (4.1, digest 3), environment (2.7, 4.2), disturbance (4.4) and the simulated plant (2.15, 2.16).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "arm_fixture.hpp"
#include "teleop/plant/simulated_arm.hpp"

using namespace teleop;
using J = Vec<2>;

TEST(HumanOperator, SineHasConfiguredPeriodAmplitudeAndZeroMean) {
  HumanInputConfig c;  // Case 1: sin(0.1 pi t), sin(pi t / 5)
  HumanOperator h(c);
  double mean0 = 0, peak0 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double t = 20.0 * k / n;
    const J a = h.torque(t), b = h.torque(t + 20.0);
    EXPECT_NEAR(a(0), b(0), 1e-9);                       // period 20 s
    EXPECT_NEAR(a(1), h.torque(t + 10.0)(1), 1e-9);      // period 10 s
    mean0 += a(0) / n;
    peak0 = std::max(peak0, std::fabs(a(0)));
  }
  EXPECT_NEAR(mean0, 0.0, 1e-3);
  EXPECT_NEAR(peak0, 1.0, 1e-6);
}

TEST(HumanOperator, SquareTakesOnlyPlusMinusAmplitude) {
  HumanInputConfig c;
  c.kind = HumanInputConfig::Kind::kSquare;
  c.amplitude = {1.5, 0.5};
  HumanOperator h(c);
  int pos = 0, neg = 0;
  for (int k = 1; k < 4000; ++k) {
    const J a = h.torque(k * 0.01 + 1e-4);
    EXPECT_TRUE(a(0) == 1.5 || a(0) == -1.5);
    EXPECT_TRUE(a(1) == 0.5 || a(1) == -0.5);
    (a(0) > 0 ? pos : neg)++;
  }
  EXPECT_NEAR(static_cast<double>(pos) / (pos + neg), 0.5, 0.01);  // 50 % duty cycle
}

TEST(HumanOperator, StepAndZero) {
  HumanInputConfig c;
  c.kind = HumanInputConfig::Kind::kStep;
  c.step_time_s = {1.0, 2.0};
  HumanOperator h(c);
  EXPECT_EQ(h.torque(0.5), J(0, 0));
  EXPECT_EQ(h.torque(1.5), J(1, 0));
  EXPECT_EQ(h.torque(2.5), J(1, 1));
  c.kind = HumanInputConfig::Kind::kZero;
  EXPECT_EQ(HumanOperator(c).torque(3.0), J(0, 0));
}

TEST(HumanOperator, CsvReplayInterpolatesLinearlyAndHolds) {
  HumanInputConfig c;
  c.kind = HumanInputConfig::Kind::kCsv;
  c.csv_t = {0.0, 1.0, 3.0};
  c.csv_tau = {{0.0, 1.0}, {2.0, 1.0}, {-2.0, 0.0}};
  HumanOperator h(c);
  EXPECT_NEAR(h.torque(0.5)(0), 1.0, 1e-12);
  EXPECT_NEAR(h.torque(2.0)(0), 0.0, 1e-12);
  EXPECT_NEAR(h.torque(2.0)(1), 0.5, 1e-12);
  EXPECT_EQ(h.torque(10.0), J(-2.0, 0.0));
  EXPECT_EQ(h.torque(-1.0), J(0.0, 1.0));
  c.csv_t.clear();
  c.csv_tau.clear();
  EXPECT_THROW(HumanOperator{c}, std::invalid_argument);
}

TEST(Environment, SpringDamperAndContactBoundary) {
  EnvironmentConfig c;  // foam: B = 4.5, K = 100, C = -0.2
  Environment env(c);
  EXPECT_NEAR(env.torque(J(0.01, -0.02), J(0.1, 0.0))(0), 4.5 * 0.1 + 100 * 0.01 - 0.2, 1e-12);
  EXPECT_NEAR(env.torque(J(0.01, -0.02), J(0.1, 0.0))(1), 100 * -0.02 - 0.2, 1e-12);
  c.contact_enabled = true;
  c.q_contact = {0.0, 0.0};
  Environment wall(c);
  EXPECT_EQ(wall.torque(J(-0.1, 0.05), J(1.0, 1.0))(0), 0.0);  // away from the foam
  EXPECT_GT(wall.torque(J(-0.1, 0.05), J(1.0, 1.0))(1), 0.0);
  EXPECT_FALSE(wall.in_contact(J(-0.1, 0.05))(0));
}

TEST(SimulatedArm, ConservesEnergyWithoutInputsAndDamping) {
  // No actuator torque, no disturbance, zero human input: E = T + U is conserved by the plant.
  ExperimentConfig cfg;
  cfg.disturbance.amplitude = {0.0, 0.0};
  cfg.human.kind = HumanInputConfig::Kind::kZero;
  cfg.master.q0 = {0.3, -0.5};
  auto arm = SimulatedArm::make_master(cfg);
  const test::ModelEval m{arm->model()};
  auto energy = [&](const ArmState& s) {
    const double U = cfg.arm.g * ((cfg.arm.m1 + cfg.arm.m2) * cfg.arm.l1 * std::sin(s.q(0)) +
                                  cfg.arm.m2 * cfg.arm.l2 * std::sin(s.q(0) + s.q(1)));
    return 0.5 * s.qdot.dot(m.inertia(s.q, arm->theta()) * s.qdot) + U;
  };
  const double E0 = energy(arm->read());
  for (int k = 0; k < 2000; ++k) arm->advance(1e-3);
  EXPECT_NEAR(energy(arm->read()), E0, 1e-6 * std::fabs(E0) + 1e-9);
  EXPECT_GT(arm->read().qdot.norm(), 0.1);  // it did move (falls under gravity)
}

TEST(SimulatedArm, SlaveFeelsTheEnvironmentAndReportsIt) {
  ExperimentConfig cfg;
  cfg.slave.q0 = {0.05, 0.0};
  auto arm = SimulatedArm::make_slave(cfg);
  const ArmState s = arm->read();
  EXPECT_NEAR(s.tau_interaction(0), 100 * 0.05 - 0.2, 1e-12);  // sensor: tau_ext
}

TEST(SimulatedArm, SharedDisturbanceGivesEachArmTheSameDeltaAsItsOwn) {
  // The simulator's slave shares the master's Delta(t) (evaluated once per time point for both):
  // each arm's trajectory is the one it has with a Delta of its own, bit for bit.
  ExperimentConfig cfg;
  cfg.master.q0 = {0.2, -0.1};
  cfg.slave.q0 = {0.05, 0.02};
  auto master = SimulatedArm::make_master(cfg);
  auto slave = SimulatedArm::make_slave(cfg, *master);
  auto master_own = SimulatedArm::make_master(cfg);
  auto slave_own = SimulatedArm::make_slave(cfg);
  for (auto* a : {master.get(), slave.get(), master_own.get(), slave_own.get()}) a->write(J(0.3, -0.2));
  for (int k = 0; k < 3000; ++k) {
    master->advance(1e-3);
    slave->advance(1e-3);
    master_own->advance(1e-3);
    slave_own->advance(1e-3);
  }
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(master->read().q(j), master_own->read().q(j));
    EXPECT_EQ(slave->read().q(j), slave_own->read().q(j));
    EXPECT_EQ(slave->read().qdot(j), slave_own->read().qdot(j));
  }
  EXPECT_NE(master->read().q(0), slave->read().q(0));  // two different arms
  // Delta itself: the kept points give the values a fresh evaluation gives.
  Disturbance d(cfg.disturbance), fresh(cfg.disturbance);
  for (const double t : {0.1, 0.2, 0.1, 0.3, 0.2, 0.3}) EXPECT_EQ(d.at(t), Disturbance(cfg.disturbance).at(t)) << t;
  EXPECT_NEAR(fresh.at(0.125)(0), 3.0 * std::sin(4.0 * M_PI / 3.0 * 0.125), 1e-15);  // (4.4)
}

// Bits of a double (EXPECT_EQ on doubles would take -0.0 == 0.0).
static std::uint64_t bits_of(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(SimulatedArm, TrajectoryDoesNotDependOnWhenItIsRead) {
  // read() has no effect on the state: the same bits however often the arm is read (its caches
  // of tau_hum and Delta are keyed by t, not by who asked first).
  ExperimentConfig cfg;
  cfg.master.q0 = {0.2, -0.4};
  auto read_every = SimulatedArm::make_master(cfg);
  auto read_never = SimulatedArm::make_master(cfg);
  for (auto* a : {read_every.get(), read_never.get()}) a->write(J(0.3, -0.2));
  for (int k = 0; k < 2000; ++k) {
    if (k % 3 != 2) (void)read_every->read();
    read_every->advance(1e-3);
    read_never->advance(1e-3);
  }
  const ArmState a = read_every->read(), b = read_never->read();
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(bits_of(a.q(j)), bits_of(b.q(j)));
    EXPECT_EQ(bits_of(a.qdot(j)), bits_of(b.qdot(j)));
  }
}

TEST(HumanOperator, TwoTimesInOnePassEqualTwoCallsBitForBit) {
  // torque_into2 (the plant's RK4 points t + dt/2, t + dt) against torque_into at each, for every kind.
  using Kind = HumanInputConfig::Kind;
  for (const Kind kind : {Kind::kSine, Kind::kSquare, Kind::kStep, Kind::kZero}) {
    HumanInputConfig c;
    c.kind = kind;
    c.amplitude = {1.0, 0.7};
    c.offset = {0.1, -0.2};
    const HumanOperator paired(c), single(c);
    for (int k = 0; k < 60000; ++k) {
      const double ta = k * 1e-3 + 5e-4, tb = (k + 1) * 1e-3;
      J a, b, a1, b1;
      paired.torque_into2(ta, tb, a, b);
      single.torque_into(ta, a1);
      single.torque_into(tb, b1);
      for (int j = 0; j < 2; ++j) {
        ASSERT_EQ(bits_of(a(j)), bits_of(a1(j))) << static_cast<int>(kind) << " joint " << j << " at " << ta;
        ASSERT_EQ(bits_of(b(j)), bits_of(b1(j))) << static_cast<int>(kind) << " joint " << j << " at " << tb;
      }
    }
  }
}

TEST(HumanInteraction, PairKeepsTheLaterTimeAndANewTimeIsEvaluated) {
  HumanInputConfig c;  // Case 1's sines
  const HumanInteraction h(c);
  const HumanOperator fresh(c);
  J a, b;
  h.at2(0.2505, 0.251, a, b);
  EXPECT_EQ(JointVec(h.at(0.251)), JointVec(b));  // the step's end point: the kept value
  EXPECT_EQ(JointVec(h.at(0.3)), fresh.torque(0.3));  // another t: evaluated, not the kept one
  EXPECT_NE(JointVec(h.at(0.3)), JointVec(b));
}

// The age of an external arm's state in control periods (DdsArmDriver::read, the driver deadline's
// input): 0 while fresh, the periods rounded, non-decreasing in the age, and defined for any age a
// wire time can give (a first state announced for t_exp = -1.7e308 before the start: llround of
// 1.7e311 periods is out of range, and only this platform's LLONG_MIN made it fail safe).
TEST(ArmDriver, PeriodsSinceUpdateAreDefinedForAnyAge) {
  const double dt = 1e-3;
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(periods_since_update_of(0.0, dt), 0u);
  EXPECT_EQ(periods_since_update_of(0.5e-3, dt), 0u);
  EXPECT_EQ(periods_since_update_of(-3.0, dt), 0u);  // a state newer than the tick: fresh
  EXPECT_EQ(periods_since_update_of(1e-3, dt), 1u);
  EXPECT_EQ(periods_since_update_of(20e-3, dt), 20u);
  EXPECT_EQ(periods_since_update_of(1.7e308, dt), kMax);
  EXPECT_EQ(periods_since_update_of(std::numeric_limits<double>::infinity(), dt), kMax);
  EXPECT_EQ(periods_since_update_of(std::numeric_limits<double>::quiet_NaN(), dt), kMax);
  std::uint64_t last = 0;
  for (double age = 0.0; age < 1e19 * dt; age = age * 1.7 + 1e-4) {
    const std::uint64_t p = periods_since_update_of(age, dt);
    EXPECT_GE(p, last) << age;
    if (age < 1e12 * dt) {
      EXPECT_LE(std::abs(static_cast<double>(p) - age / dt), 0.5 + 1e-9 * age / dt) << age;
    }
    last = p;
  }
}
