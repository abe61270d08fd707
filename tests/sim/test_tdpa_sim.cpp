// controller.type=tdpa through the simulator's loop cores (ClosedLoopSim), Case 1 (sine) and
// Case 2 (square), with the default 0-2 s per-sample delays and with a smooth delay process.
// Bounds stated here, over the whole run: no divergence; every torque within tau_max; the slave is
// never thrown (|q_s| <= 0.1 rad: it follows its reference only as far as the channel's energy
// allows); the channel's slave end never puts out more than the master has put in (W_s >= 0 up to
// rounding) and the master port's observer stays above -3 % of the energy the master has put in.
// And no fault: the master's local damping (controller.tdpa.master_damping, the operator's hand)
// keeps the thesis's Delta_m (4.4) from throwing it past qdot_max (without it: safe stop in 0.3 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/sim/closed_loop_sim.hpp"
#include "teleop/system/tdpa_controller.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

ExperimentConfig tdpa_config(const std::string& name, const std::vector<std::string>& extra) {
  std::vector<std::string> sets = {"controller.type=tdpa", "run.duration_s=30", "run.window_s=10"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/" + name, sets);
}

struct Observed {
  double w_s_min = 0.0, w_m_min = 0.0, e_m_in_at_w_m_min = 0.0, q_s_max = 0.0;
};

Observed run(const ExperimentConfig& cfg, nlohmann::json& summary) {
  ClosedLoopSim sim(cfg);
  const auto& master = dynamic_cast<const TdpaMaster&>(sim.master_core().controller());
  const auto& slave = dynamic_cast<const TdpaSlave&>(sim.slave_core().controller());
  Observed o;
  while (sim.steps_done() < sim.total_steps() && sim.step()) {
    o.w_s_min = std::min(o.w_s_min, slave.observed().minCoeff());
    if (master.observed().minCoeff() < o.w_m_min) {
      o.w_m_min = master.observed().minCoeff();
      o.e_m_in_at_w_m_min = master.energy().in().sum();
    }
    const auto& r = sim.last_record();
    for (double q : r.q_s) o.q_s_max = std::max(o.q_s_max, std::fabs(q));
  }
  summary = sim.summary();
  return o;
}

void expect_bounds(const ExperimentConfig& cfg) {
  nlohmann::json s;
  const Observed o = run(cfg, s);
  std::printf("fault '%s'; W_s min %.3g J, W_m min %.3g J (E_m^in then %.3g J); |q_s| max %.3g rad; "
              "tau_m peak %s, tau_s peak %s\n",
              s["fault"].is_null() ? "" : s["fault"].get<std::string>().c_str(), o.w_s_min, o.w_m_min,
              o.e_m_in_at_w_m_min, o.q_s_max, s["tau_m_peak"].dump().c_str(), s["tau_s_peak"].dump().c_str());
  EXPECT_FALSE(s["diverged"].get<bool>());
  EXPECT_TRUE(s["fault"].is_null()) << s["fault"];  // with the master's local damping the whole case runs
  for (int j = 0; j < experiment_joints(cfg); ++j) {
    const auto i = static_cast<std::size_t>(j);
    EXPECT_LE(s["tau_m_peak"][i].get<double>(), cfg.safety.master.tau_max[i]);
    EXPECT_LE(s["tau_s_peak"][i].get<double>(), cfg.safety.slave.tau_max[i]);
  }
  EXPECT_LE(o.q_s_max, 0.1);
  EXPECT_GE(o.w_s_min, -1e-9);
  // The master port's observer is not exact (docs/controllers/tdpa.md): over the whole case with
  // the master's local damping, measured W_m min = 1.4 - 2.0 % of E_m^in (seed 1, four cases).
  EXPECT_GE(o.w_m_min, -0.03 * o.e_m_in_at_w_m_min - 1e-9);
}

using teleop::test::kSmooth;

TEST(TdpaSim, Case1SineUniformDelays) { expect_bounds(tdpa_config("case1_sine.yaml", {})); }
TEST(TdpaSim, Case1SineSmoothDelays) { expect_bounds(tdpa_config("case1_sine.yaml", kSmooth)); }
TEST(TdpaSim, Case2SquareUniformDelays) { expect_bounds(tdpa_config("case2_square.yaml", {})); }
TEST(TdpaSim, Case2SquareSmoothDelays) { expect_bounds(tdpa_config("case2_square.yaml", kSmooth)); }

}  // namespace
}  // namespace teleop
