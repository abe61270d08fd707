// The 7-DOF closed loop (issue 8): two Franka Panda arms on config/panda_sine.yaml under its 0-2 s
// random delays, 30 s through ClosedLoopSim. Bounds, each argued from the design, not from a run:
// - no fault and no safe mode, every logged value finite;
// - e_ps RMS per joint over the final 10 s below A w T_max: the slave tracks the received q_m(t - T1),
//   whose age is at most the channel's largest delay T_max = 2 s (the newest-sample policy only
//   shortens it), and over T_max the design's motion A sin(w t) (A = 0.05 rad, w = 2 pi / 20 s,
//   docs/arms/panda.md) moves at most A w T_max = 0.0314 rad; the slave's sliding surface
//   delta_s = 0 keeps e_ps below the received reference's change over its age (§3.4). A slave that
//   is pushed out by the foam (the start with Case 1's prior: 0.25 rad on joint 4) fails it;
// - theta_ext_hat inside the estimator's box (3.39) at every tick, and converging: its distance to
//   the true foam (relative per component) is smaller over the last third than over the first;
// - the arm-parameter estimates finite and below run.divergence_bound, and the gravity they predict
//   at q0, G(q0; theta_hat), within each joint's tau_max: an estimate that asks for more torque than
//   the arm has to hold itself still has drifted (the true G(q0) needs a fraction of it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "closed_loop_run.hpp"
#include "teleop/plant/arm_from_config.hpp"

namespace teleop {
namespace {

constexpr double kDuration = 30.0, kWindow = 10.0;

bool all_finite(const TelemetryRecord& r) {
  const JointVec* joint[] = {&r.q_d, &r.q_m, &r.e_pm, &r.tau_hum, &r.tau_m, &r.qdot_m, &r.q_s, &r.q_m_rx,
                             &r.e_ps, &r.tau_s, &r.tau_ext, &r.tau_ext_hat, &r.qdot_s};
  for (const JointVec* v : joint)
    if (!v->allFinite()) return false;
  for (double v : r.theta_ext_hat)
    if (!std::isfinite(v)) return false;
  return r.theta_m_hat.allFinite() && r.theta_s_hat.allFinite();
}

TEST(PandaClosedLoop, ConvergesUnderRandomDelaysWithinTheStatedBounds) {
  const ExperimentConfig cfg = test::load_shipped("panda_sine.yaml", {"run.duration_s=30", "run.window_s=10"});
  const ArmModel model = arm_model(cfg.arm);
  const int n = model.joints();
  ASSERT_EQ(n, 7);
  ClosedLoopSim sim(cfg);
  ASSERT_EQ(sim.joints(), 7);
  const double T_max = std::max(cfg.channel.forward.max_s, cfg.channel.backward.max_s);
  const double A = 0.05, w = 2.0 * M_PI / 20.0;  // the design's motion (docs/arms/panda.md)
  const double e_ps_bound = A * w * T_max;
  ASSERT_LT(e_ps_bound, A);  // a bound tighter than the motion itself
  const auto& est = cfg.estimator;
  const EnvParamArray truth{cfg.environment.B, cfg.environment.K, cfg.environment.C};
  auto distance = [&](const std::array<double, 3>& th) {
    double d = 0.0;
    for (int i = 0; i < 3; ++i) d += std::pow((th[i] - truth[i]) / std::max(std::abs(truth[i]), 1.0), 2);
    return std::sqrt(d);
  };
  ArmData data(model);
  const JointVec q0 = Eigen::Map<const Eigen::VectorXd>(cfg.master.q0.data(), n);
  const auto steps = sim.total_steps();
  JointVec sq = JointVec::Zero(n);
  std::uint64_t in_window = 0;
  double d_first = 0.0, d_last = 0.0;
  std::uint64_t n_first = 0, n_last = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    ASSERT_TRUE(sim.step()) << sim.divergence();
    const TelemetryRecord& r = sim.last_record();
    ASSERT_FALSE(sim.faulted()) << "t = " << r.t << ": " << sim.fault();
    ASSERT_TRUE(all_finite(r)) << "t = " << r.t;
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(r.theta_ext_hat[i], est.min[i]) << "theta_ext_hat[" << i << "] t = " << r.t;
      ASSERT_LE(r.theta_ext_hat[i], est.max[i]) << "theta_ext_hat[" << i << "] t = " << r.t;
    }
    if (3 * k < steps) d_first += distance(r.theta_ext_hat), ++n_first;
    if (3 * k >= 2 * steps) d_last += distance(r.theta_ext_hat), ++n_last;
    if (r.t >= kDuration - kWindow) sq += r.e_ps.cwiseAbs2(), ++in_window;
    if (k % 1000 == 0) {  // the estimates, once per simulated second
      for (const ParamVec* th : {&r.theta_m_hat, &r.theta_s_hat}) {
        ASSERT_LE(th->cwiseAbs().maxCoeff(), cfg.run.divergence_bound) << "t = " << r.t;
        const JointVec G = base_gravity(model, data, q0, *th);
        for (int j = 0; j < n; ++j)
          ASSERT_LE(std::abs(G(j)), cfg.safety.slave.tau_max[j]) << "G_hat(q0)[" << j << "] t = " << r.t;
      }
    }
  }
  EXPECT_EQ(sim.master_core().safety().safe_mode_ticks(), 0u);
  EXPECT_EQ(sim.slave_core().safety().safe_mode_ticks(), 0u);
  ASSERT_GT(in_window, 0u);
  for (int j = 0; j < n; ++j) {
    const double rms = std::sqrt(sq(j) / static_cast<double>(in_window));
    EXPECT_LT(rms, e_ps_bound) << "e_ps RMS joint " << j + 1;
    std::printf("e_ps RMS (final %g s) joint %d: %.3g rad (bound %.3g)\n", kWindow, j + 1, rms, e_ps_bound);
  }
  EXPECT_LT(d_last / n_last, d_first / n_first) << "theta_ext_hat does not approach the foam";
  std::printf("theta_ext_hat distance to the foam: first third %.4g, last third %.4g\n", d_first / n_first,
              d_last / n_last);
}

}  // namespace
}  // namespace teleop
