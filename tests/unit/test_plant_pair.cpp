// SimulatedArm::advance_pair (the simulator's two plants in one RK4, a lane each) against each arm's
// own advance() (the nodes' path), bit for bit: the lanes must compute what the scalar code does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>

#include "teleop/plant/simulated_arm.hpp"

using namespace teleop;
using J = Vec<2>;

namespace {

std::uint64_t bits_of(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// A torque that depends on the state (not a HumanInteraction or an EnvironmentInteraction): the
// pair's third right-hand-side branch, through the virtual on_arm2.
class ViscousWall final : public Interaction {
 public:
  JVec on_arm(double t, const JVec& q, const JVec& qdot) const override {
    return -3.0 * qdot - 20.0 * q + JVec::Constant(q.size(), 0.1 * std::sin(t));
  }
  JVec measured(double t, const JVec& q, const JVec& qdot) const override { return -on_arm(t, q, qdot); }
  JointMask in_contact(const JVec& q) const override { return JointMask::Constant(q.size(), true); }
};

struct PairCase {
  std::string name;
  ExperimentConfig cfg;
  bool generic_slave = false;  // the slave driven by ViscousWall
  double torque_scale = 1.0;   // of the random torques written each step
};

// Runs `steps` steps of the pair (paired) and of two arms of their own (single), writing the same
// random torques to both; every state after every step must match bit for bit.
void expect_pair_is_single(const PairCase& c, int steps) {
  const ExperimentConfig& cfg = c.cfg;
  auto make = [&](bool master, const SimulatedArm* share) -> std::unique_ptr<SimulatedArm> {
    if (master) return SimulatedArm::make_master(cfg);
    if (c.generic_slave) {
      const JointVec q0 = JointVec::Map(cfg.slave.q0.data(), 2), qd0 = JointVec::Map(cfg.slave.qdot0.data(), 2);
      return std::make_unique<SimulatedArm>(cfg.arm, cfg.disturbance, std::make_unique<ViscousWall>(), q0, qd0);
    }
    return share ? SimulatedArm::make_slave(cfg, *share) : SimulatedArm::make_slave(cfg);
  };
  auto pm = make(true, nullptr), ps = make(false, pm.get());  // the simulator's: Delta shared
  auto sm = make(true, nullptr), ss = make(false, nullptr);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-c.torque_scale, c.torque_scale);
  const double dt = 1.0 / cfg.run.rate_hz;
  for (int k = 0; k < steps; ++k) {
    const J tm(u(rng), u(rng)), ts(u(rng), u(rng));
    pm->write(tm);
    sm->write(tm);
    ps->write(ts);
    ss->write(ts);
    (void)pm->read();  // as the loop cores do before the step (tau_hum's cache)
    (void)sm->read();
    SimulatedArm::advance_pair(*pm, *ps, dt);
    sm->advance(dt);
    ss->advance(dt);
    const ArmState a = pm->read(), b = sm->read(), x = ps->read(), y = ss->read();
    for (int j = 0; j < 2; ++j) {
      ASSERT_EQ(bits_of(a.q(j)), bits_of(b.q(j))) << c.name << ": master q" << j + 1 << " at step " << k;
      ASSERT_EQ(bits_of(a.qdot(j)), bits_of(b.qdot(j))) << c.name << ": master qdot" << j + 1 << " at step " << k;
      ASSERT_EQ(bits_of(x.q(j)), bits_of(y.q(j))) << c.name << ": slave q" << j + 1 << " at step " << k;
      ASSERT_EQ(bits_of(x.qdot(j)), bits_of(y.qdot(j))) << c.name << ": slave qdot" << j + 1 << " at step " << k;
    }
    ASSERT_EQ(pm->t(), sm->t());
    ASSERT_EQ(ps->t(), ss->t());
  }
}

}  // namespace

TEST(SimulatedArmPair, TwoLinkLanesAreEachArmsOwnRk4BitForBit) {
  std::vector<PairCase> cases;
  {
    PairCase c{"case 1", ExperimentConfig{}};
    c.cfg.master.q0 = {0.2, -0.1};
    c.cfg.slave.q0 = {0.05, 0.02};
    cases.push_back(c);
  }
  {
    // q = 0 exactly: sin q = 0, the series' bound is 0, so the stages take the scalar fallback.
    PairCase c{"at zero", ExperimentConfig{}};
    c.cfg.master.q0 = {0.0, 0.0};
    c.cfg.slave.q0 = {0.0, 0.0};
    c.torque_scale = 1e-9;
    cases.push_back(c);
  }
  {
    // Fast motion: |qdot| dt / 2 above the series' 2^-6, both lanes and one lane at a time.
    PairCase c{"fast", ExperimentConfig{}};
    c.cfg.master.q0 = {0.4, 0.6};
    c.cfg.master.qdot0 = {60.0, -45.0};
    c.cfg.slave.q0 = {0.3, -0.2};
    c.cfg.slave.qdot0 = {0.5, 80.0};
    c.torque_scale = 50.0;
    cases.push_back(c);
  }
  {
    // The environment only where q_s >= q_contact (digest 4): the contact switches within steps.
    PairCase c{"contact boundary", ExperimentConfig{}};
    c.cfg.environment.contact_enabled = true;
    c.cfg.environment.q_contact = {0.01, -0.01};
    c.cfg.slave.q0 = {0.0, 0.0};
    c.cfg.slave.qdot0 = {0.8, -0.6};
    c.torque_scale = 20.0;
    cases.push_back(c);
  }
  {
    PairCase c{"generic interaction, other masses", ExperimentConfig{}};
    c.generic_slave = true;
    c.cfg.arm.m1 = 2.5;
    c.cfg.arm.l2 = 0.3;
    c.cfg.slave.q0 = {-0.7, 1.2};
    c.cfg.run.rate_hz = 250.0;
    cases.push_back(c);
  }
  for (const PairCase& c : cases) expect_pair_is_single(c, 3000);
}

TEST(SimulatedArmPair, OtherArmModelsAdvanceEachArm) {
  // The linear plant (6.8) has no lane form: advance_pair is each arm's advance().
  PairCase c{"linear", ExperimentConfig{}};
  c.cfg.arm.model = ArmModelKind::kLinear;
  c.cfg.slave.q0 = {0.05, 0.02};
  expect_pair_is_single(c, 500);
}

TEST(SimulatedArmPair, RefusesOneArmTwice) {
  ExperimentConfig cfg;
  auto arm = SimulatedArm::make_master(cfg);
  EXPECT_THROW(SimulatedArm::advance_pair(*arm, *arm, 1e-3), std::invalid_argument);
}
