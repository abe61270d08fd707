// WaveMaster / WaveSlave (§6.1) on simulated arms, the loop closed here with a pure delay of whole
// periods (std::deque), before the loop cores run them. Independent properties:
// - the channel between the two adapters stores exactly the waves in flight (E >= 0), on the closed loop;
// - under a constant operator torque the loop settles where the hand calculation puts it: the slave
//   at rest in the spring with F_s = tau_ext, the master creeping at w = tau_hum / (B + kv) (wave drift);
// - on the two-link plant the gravity compensation holds both arms at rest, and without it they fall;
// - a non-finite received wave latches a fault naming it; a hold sends v_s = 0, a fault hold u_m = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>

#include "teleop/plant/simulated_arm.hpp"
#include "teleop/system/wave_controller.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;
using teleop::test::kTwoLinkJoints;
using teleop::test::kTwoLinkParams;

ExperimentConfig linear_config() {
  ExperimentConfig c;
  c.arm.model = ArmModelKind::kLinear;  // J = diag(4, 3), B = 2 I (6.9)
  c.controller.type = ControllerType::kWave;
  return c;
}

/// Both sides, their plants and a constant delay of D periods in each direction.
struct WaveLoop {
  explicit WaveLoop(const ExperimentConfig& c, int delay_periods)
      : cfg(c),
        dt(1.0 / c.run.rate_hz),
        D(delay_periods),
        master(c, dt),
        slave(c, dt),
        marm(SimulatedArm::make_master(c)),
        sarm(SimulatedArm::make_slave(c)),
        msafety(1, TelemetrySide::kMaster, dt, kTwoLinkJoints, kTwoLinkParams),
        ssafety(1, TelemetrySide::kSlave, dt, kTwoLinkJoints, kTwoLinkParams) {}

  /// One period: both sides step on the samples that arrive now, send, and the plants advance.
  /// Returns P_in_master - P_out_slave of this period.
  double tick() {
    const double t = static_cast<double>(k) * dt;
    const ArmState ms = marm->read(), ss = sarm->read();
    const ForwardSample* frx = fwd.size() > static_cast<std::size_t>(D) ? &fwd.front() : nullptr;
    const BackwardSample* brx = bwd.size() > static_cast<std::size_t>(D) ? &bwd.front() : nullptr;
    TickChecks mc(msafety, t, cfg.run.divergence_bound), sc(ssafety, t, cfg.run.divergence_bound);
    TelemetryRecord mrec, srec;
    const V2 tau_m = master.step(ms, brx, mc, mrec);
    const V2 tau_s = slave.step(ss, frx, sc, srec);
    const double p = WaveMasterPort::power_in(master.port_velocity(), master.port()) -
                     WaveSlavePort::power_out(slave.port());
    if (frx) fwd.pop_front();
    if (brx) bwd.pop_front();
    ForwardSample f(kTwoLinkJoints);
    f.q = ms.q;
    master.fill(ms, f);
    BackwardSample b(kTwoLinkJoints);
    slave.fill(ss, b);
    fwd.push_back(f);
    bwd.push_back(b);
    marm->write(tau_m);
    sarm->write(tau_s);
    marm->advance(dt);
    sarm->advance(dt);
    ++k;
    return p;
  }
  /// 1/2 dt sum of |u|^2 + |v|^2 over what is in flight (sent, not yet used).
  double in_flight() const {
    double e = 0.0;
    for (const auto& f : fwd) e += 0.5 * f.w.squaredNorm() * dt;
    for (const auto& b : bwd) e += 0.5 * b.w.squaredNorm() * dt;
    return e;
  }

  ExperimentConfig cfg;
  double dt;
  int D;
  WaveMaster master;
  WaveSlave slave;
  std::unique_ptr<SimulatedArm> marm, sarm;
  SafetySupervisor msafety, ssafety;
  std::deque<ForwardSample> fwd;
  std::deque<BackwardSample> bwd;
  std::uint64_t k = 0;
};

TEST(WaveController, ChannelBetweenTheAdaptersStoresTheWavesInFlight) {
  ExperimentConfig c = linear_config();  // Case 1 operator, foam, disturbance of §4.4
  WaveLoop loop(c, 500);                 // T1 = T2 = 0.5 s
  double E = 0.0, E_min = 0.0, worst = 0.0;
  for (int i = 0; i < 30000; ++i) {  // 30 s
    E += loop.tick() * loop.dt;
    E_min = std::min(E_min, E);
    // After the tick, the samples in the deques are the ones sent and not yet used.
    worst = std::max(worst, std::abs(E - loop.in_flight()) / (1e-3 + loop.in_flight()));
  }
  EXPECT_FALSE(loop.msafety.faulted()) << loop.msafety.fault();
  EXPECT_FALSE(loop.ssafety.faulted()) << loop.ssafety.fault();
  EXPECT_LT(worst, 1e-9);
  EXPECT_GE(E_min, 0.0);
}

TEST(WaveController, ConstantOperatorTorqueSettlesAtTheHandCalculatedDrift) {
  ExperimentConfig c = linear_config();
  c.human.kind = HumanInputConfig::Kind::kStep;
  c.human.amplitude = {1.0, 0.5};
  c.human.step_time_s = {0.0, 0.0};
  c.disturbance.amplitude = {0.0, 0.0};
  WaveLoop loop(c, 300);
  for (int i = 0; i < 120000; ++i) loop.tick();  // 120 s
  const ArmState ms = loop.marm->read(), ss = loop.sarm->read();
  const auto& env = c.environment;
  for (int j = 0; j < 2; ++j) {
    const double B = c.arm.damping[j], kv = c.controller.wave.slave_kv[j], tau = c.human.amplitude[j];
    const double w = tau / (B + kv), F = kv * w;  // master: B w = tau_hum - F_m; slave port: F_s = kv w
    EXPECT_NEAR(ms.qdot(j), w, 1e-4 * w) << "joint " << j + 1;
    EXPECT_NEAR(ss.qdot(j), 0.0, 1e-6) << "joint " << j + 1;
    EXPECT_NEAR(ss.q(j), (F - env.C) / env.K, 1e-6) << "joint " << j + 1;  // tau_ext = K q_s + C = F_s
    EXPECT_NEAR(loop.slave.port().F(j), F, 1e-4 * F) << "joint " << j + 1;
    EXPECT_NEAR(loop.master.port().F(j), F, 1e-4 * F) << "joint " << j + 1;
  }
}

TEST(WaveController, GravityCompensationHoldsTheTwoLinkArmsAtRest) {
  for (const bool comp : {true, false}) {
    ExperimentConfig c;  // two_link plant
    c.controller.type = ControllerType::kWave;
    c.controller.wave.gravity_compensation = comp;
    c.human.kind = HumanInputConfig::Kind::kZero;
    c.disturbance.amplitude = {0.0, 0.0};
    c.environment.contact_enabled = true;
    c.environment.q_contact = {10.0, 10.0};  // never reached
    c.master.q0 = c.slave.q0 = {0.4, -0.3};
    WaveLoop loop(c, 200);
    for (int i = 0; i < 3000; ++i) loop.tick();
    const double moved = std::max((loop.marm->read().q - V2(0.4, -0.3)).cwiseAbs().maxCoeff(),
                                  (loop.sarm->read().q - V2(0.4, -0.3)).cwiseAbs().maxCoeff());
    if (comp)
      EXPECT_LT(moved, 1e-12);
    else
      EXPECT_GT(moved, 0.1);  // the arms fall (through the channel's damping only)
  }
}

TEST(WaveController, LinearPlantHasNoGravityTerm) {
  const ExperimentConfig c = linear_config();
  WaveMaster m(c, 1e-3);
  WaveSlave s(c, 1e-3);
  EXPECT_EQ(m.gravity_hat(V2(0.4, -0.3)), V2::Zero());
  EXPECT_EQ(s.gravity_hat(V2(0.4, -0.3)), V2::Zero());
}

TEST(WaveController, NonFiniteWaveFaultsAndHoldsSendNothing) {
  const ExperimentConfig c = linear_config();
  WaveMaster m(c, 1e-3);
  WaveSlave s(c, 1e-3);
  SafetySupervisor ms(1, TelemetrySide::kMaster, 1e-3, kTwoLinkJoints, kTwoLinkParams);
  SafetySupervisor ss(1, TelemetrySide::kSlave, 1e-3, kTwoLinkJoints, kTwoLinkParams);
  ArmState arm(kTwoLinkJoints);
  arm.qdot = V2(0.3, -0.2);
  TelemetryRecord rec(kTwoLinkJoints, kTwoLinkParams);
  // A normal step sends a non-zero u_m; a period without a step (fault hold) sends zero.
  TickChecks mc(ms, 0.0, 1000.0);
  BackwardSample b(kTwoLinkJoints);
  b.w = V2(0.1, 0.2);
  EXPECT_NE(m.step(arm, &b, mc, rec), V2::Zero());
  EXPECT_TRUE(std::isnan(rec.q_d[0]) && std::isnan(rec.theta_m_hat[0]));
  EXPECT_EQ(rec.tau_fb[0], m.port().F(0));  // the operator feels F_m
  EXPECT_EQ(rec.tau_fb[1], m.port().F(1));
  ForwardSample f(kTwoLinkJoints);
  m.fill(arm, f);
  EXPECT_NE(f.w, V2::Zero());
  m.fill(arm, f);
  EXPECT_EQ(f.w, V2::Zero());
  // A non-finite received v_m: zero torque, fault named v_m.
  b.w(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(m.step(arm, &b, mc, rec), V2::Zero());
  EXPECT_TRUE(ms.faulted());
  EXPECT_NE(ms.fault().find("v_m"), std::string::npos) << ms.fault();
  // The slave: u_s non-finite faults as u_s; after a hold period it sends v_s = 0.
  TickChecks sc(ss, 0.0, 1000.0);
  ForwardSample fr(kTwoLinkJoints);
  fr.w = V2(0.5, -0.5);
  EXPECT_NE(s.step(arm, &fr, sc, rec), V2::Zero());
  BackwardSample out(kTwoLinkJoints);
  s.fill(arm, out);
  EXPECT_NE(out.w, V2::Zero());
  s.hold_step(arm, V2::Zero(), rec);
  s.fill(arm, out);
  EXPECT_EQ(out.w, V2::Zero());
  fr.w(0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.step(arm, &fr, sc, rec), V2::Zero());
  EXPECT_NE(ss.fault().find("u_s"), std::string::npos) << ss.fault();
}

}  // namespace
}  // namespace teleop
