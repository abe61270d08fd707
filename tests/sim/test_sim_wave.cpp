// controller.type wave in the closed-loop simulator (ClosedLoopSim: the loop cores, the delay
// channels and the safety layer of every controller), on the §6.1 linear plant and on the two-link
// arm, Case 1 (sine) and Case 2 (square), with the default channel (independent per-sample delays
// in [0, 2] s, newest sample kept), a smooth delay process (|T_dot| <= 0.5) and a constant 2 s delay.
// Stated bounds, for every period of the run:
// - no fault, no saturation: |tau_m|, |tau_s| below safety.*.tau_max (100, 50 N m);
// - |e_ps| <= 1.5 rad with the default channel (effective delay ~0.06 s, digest §9): the largest
//   excursion of the free master under the 1 N m operator, 1 / (w |J i w + B|) = 1.35 rad at
//   w = 0.1 pi, J = 4, B = 2, plus the slave's few centiradians in the foam; with long delays
//   (2 s constant, smooth up to 2 s) |e_ps| <= 2.5 rad: on top, the master moves for up to a round
//   trip 2T = 4 s against the channel's damping alone, at tau_hum / (B + b) = 0.25 rad/s (1 rad);
//   the safety layer's joint limit q_max = 2.9 rad is never reached (no fault);
// - the scheme's own property, channel passivity with a constant delay: the energy the channel
//   holds, E(t) = int (qdot_m . F_m - qdot_sd . F_s), never negative. It is rebuilt from the
//   telemetry: F_m = tau_fb; on the linear plant F_s = tau_s and qdot_sd = qdot_s + F_s / kv.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/sim/closed_loop_sim.hpp"
#include "teleop/util/array_eigen.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;

ExperimentConfig wave_config(const std::string& name, std::vector<std::string> sets) {
  sets.push_back("controller.type=wave");
  return load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/" + name, sets);
}

using teleop::test::kSmooth;
const std::vector<std::string> kConstant2s = {"channel.forward.process=constant", "channel.forward.value_s=2",
                                              "channel.backward.process=constant", "channel.backward.value_s=2"};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct RunFigures {
  double e_ps_max = 0.0, tau_m_max = 0.0, tau_s_max = 0.0, E_min = 0.0, E_end = 0.0;
  bool faulted = false;
  std::string fault;
};

RunFigures run(const ExperimentConfig& cfg) {
  ClosedLoopSim sim(cfg);
  const double dt = 1.0 / cfg.run.rate_hz;
  const V2 kv = to_joint_vec(cfg.controller.wave.slave_kv);
  RunFigures f;
  double E = 0.0;
  while (sim.step()) {
    const TelemetryRecord& r = sim.last_record();
    const V2 e_ps(r.e_ps[0], r.e_ps[1]);
    if (e_ps.allFinite()) f.e_ps_max = std::max(f.e_ps_max, e_ps.cwiseAbs().maxCoeff());
    f.tau_m_max = std::max({f.tau_m_max, std::abs(r.tau_m[0]) / cfg.safety.master.tau_max[0],
                            std::abs(r.tau_m[1]) / cfg.safety.master.tau_max[1]});
    f.tau_s_max = std::max({f.tau_s_max, std::abs(r.tau_s[0]) / cfg.safety.slave.tau_max[0],
                            std::abs(r.tau_s[1]) / cfg.safety.slave.tau_max[1]});
    if (cfg.arm.model == ArmModelKind::kLinear) {
      const V2 F_m(r.tau_fb[0], r.tau_fb[1]), qdot_m(r.qdot_m[0], r.qdot_m[1]);
      const V2 F_s(r.tau_s[0], r.tau_s[1]), qdot_s(r.qdot_s[0], r.qdot_s[1]);
      E += (qdot_m.dot(F_m) - (qdot_s + F_s.cwiseQuotient(kv)).dot(F_s)) * dt;
      f.E_min = std::min(f.E_min, E);
    }
  }
  f.E_end = E;
  if (cfg.arm.model != ArmModelKind::kLinear) f.E_min = f.E_end = NAN;  // F_s = tau_s - G: not rebuilt
  f.faulted = sim.faulted();
  f.fault = sim.fault();
  return f;
}

void expect_bounded(const RunFigures& f, double e_ps_bound) {
  // The run's figures, for docs/controllers/wave.md (measured, not asserted beyond the bounds).
  std::printf("  e_ps_max %.3f rad, tau_m/tau_max %.3f, tau_s/tau_max %.3f, channel E_min %.4f J, E_end %.4f J\n",
              f.e_ps_max, f.tau_m_max, f.tau_s_max, f.E_min, f.E_end);
  EXPECT_FALSE(f.faulted) << f.fault;
  EXPECT_LE(f.e_ps_max, e_ps_bound);
  EXPECT_LT(f.tau_m_max, 1.0);  // fraction of tau_max: never saturated
  EXPECT_LT(f.tau_s_max, 1.0);
}

TEST(SimWave, LinearPlantCase1SineDefaultChannel) {
  const RunFigures f = run(wave_config("case1_sine.yaml", {"arm.model=linear"}));
  expect_bounded(f, 1.5);
}

TEST(SimWave, LinearPlantCase2SquareDefaultChannel) {
  const RunFigures f = run(wave_config("case2_square.yaml", {"arm.model=linear"}));
  expect_bounded(f, 1.5);
}

TEST(SimWave, LinearPlantCase1SineSmoothDelay) {
  const RunFigures f = run(wave_config("case1_sine.yaml", std::vector<std::string>{"arm.model=linear"} + kSmooth));
  expect_bounded(f, 2.5);
}

TEST(SimWave, LinearPlantConstantDelayChannelNeverGivesOutMoreThanItTookIn) {
  for (const char* c : {"case1_sine.yaml", "case2_square.yaml"}) {
    const RunFigures f = run(wave_config(c, std::vector<std::string>{"arm.model=linear"} + kConstant2s));
    expect_bounded(f, 2.5);
    EXPECT_GE(f.E_min, -1e-9) << c;
    EXPECT_GT(f.E_end, 0.0) << c;  // waves are in flight at the end
  }
}

TEST(SimWave, TwoLinkArmCase1SineDefaultChannel) {
  const RunFigures f = run(wave_config("case1_sine.yaml", {}));
  expect_bounded(f, 1.5);
}

}  // namespace
}  // namespace teleop
