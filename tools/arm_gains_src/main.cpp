// arm_gains CONFIG: the gain procedure of docs/arms/panda.md for the config's arm model, from the
// stated design numbers (options, defaults shown by --help). Prints per joint K1, K2, K_d, the
// operator amplitude and the RK4 stiffness check of the environment at the config's rate, and
// Gamma per base parameter.
// Exit codes (teleop/exit_codes.hpp): 0 printed, 1 bad command line or config, 2 the model does not load.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "gains.hpp"
#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/model/model_error.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/util/cli.hpp"

using namespace teleop;

namespace {

constexpr double kMax = config_limits::kMaxMagnitude;  // the config's cap of every number

/// --q0's entries: n finite numbers (n = `joints`), each inside joint j's limits where the model has
/// them (a URDF chain); else the usage error naming the entry.
std::string q0_error(const std::vector<std::string>& q0, int joints, const SerialChain* chain) {
  if (static_cast<int>(q0.size()) != joints)
    return "--q0 has " + std::to_string(q0.size()) + " entries, the arm has " + std::to_string(joints) + " joints";
  for (int j = 0; j < joints; ++j) {
    std::string text = q0[j];
    const std::string bad = cli::number_in(-kMax, kMax)(text);
    const std::string entry = "--q0: entry " + std::to_string(j + 1) + " ";
    if (!bad.empty()) return entry + bad;
    const double v = std::strtod(text.c_str(), nullptr);
    if (chain && (v < chain->q_min(j) || v > chain->q_max(j)))
      return entry + "must lie within the URDF limits [" + format_number(chain->q_min(j)) + ", " +
             format_number(chain->q_max(j)) + "] rad of joint '" + chain->joint_names[j] + "' (got " + text + ")";
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arm_gains: gains of the adaptive robust controller for the config's arm (docs/arms/panda.md)"};
  std::string config;
  std::vector<std::string> q0;  // checked once the arm's joints and limits are known
  gains::Design d;
  app.add_option("CONFIG", config, "experiment config (its arm, run.rate_hz and environment are used)")->required();
  app.add_option("--q0", q0, "nominal configuration, n entries (rad) within the joint limits; default: the middle of the joint limits (urdf), else 0")->delimiter(',');
  app.add_option("--pole", d.pole, "position pole K1 (1/s)")->capture_default_str()->check(cli::number_in(0, kMax, true));
  app.add_option("--tau-v", d.tau_v, "velocity time constant (s): K2 = M_jj(q0) / tau_v")->capture_default_str()->check(cli::number_in(0, kMax, true));
  app.add_option("--disturbance", d.disturbance, "disturbance bound (N m): K_d = 5/3 of it")->capture_default_str()->check(cli::number_in(0, kMax));
  app.add_option("--amplitude", d.amplitude, "target amplitude per joint (rad)")->capture_default_str()->check(cli::number_in(0, kMax));
  app.add_option("--period", d.period, "period of the nominal motion and the operator's sine (s)")->capture_default_str()->check(cli::number_in(0, kMax, true));
  app.add_option("--gamma-scale", d.gamma_scale, "Gamma_k = scale / max(rms(Y_b column k), floor)^2")->capture_default_str()->check(cli::number_in(0, kMax, true));
  app.add_option("--rms-floor", d.rms_floor, "floor of the column RMS, as a fraction of the largest")->capture_default_str()->check(cli::number_in(0, 1, true));
  if (const int rc = cli::parse(app, "arm_gains", argc, argv); rc >= 0) return rc;
  ExperimentConfig cfg;
  try {
    cfg = load_experiment_config(config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "arm_gains: %s\n", e.what());
    return kExitUsage;
  }
  try {
    const ArmModel model = arm_model(cfg.arm);
    const ParamVec theta = arm_theta(cfg.arm);
    const int n = model.joints();
    if (const std::string bad = q0.empty() ? "" : q0_error(q0, n, model.serial_chain()); !bad.empty()) {
      cli::print_usage_error("arm_gains", bad);
      return kExitUsage;
    }
    d.q0 = JointVec::Zero(n);
    if (!q0.empty()) {
      for (int j = 0; j < n; ++j) d.q0(j) = std::strtod(q0[j].c_str(), nullptr);
    } else if (const SerialChain* c = model.serial_chain()) {
      for (int j = 0; j < n; ++j)
        d.q0(j) = std::isfinite(c->q_min(j)) && std::isfinite(c->q_max(j)) ? 0.5 * (c->q_min(j) + c->q_max(j)) : 0.0;
    }
    const gains::Environment env{cfg.environment.B, cfg.environment.K, 1.0 / cfg.run.rate_hz, cfg.environment.C};
    const gains::Result r = gains::compute(model, theta, d, env);
    std::printf("arm: n = %d, P = %d, P_b = %d; design: pole %g 1/s, tau_v %g s, disturbance %g N m, amplitude %g rad, "
                "period %g s, gamma scale %g, RMS floor %g\n",
                n, model.params(), model.base_params(), d.pole, d.tau_v, d.disturbance, d.amplitude, d.period,
                d.gamma_scale, d.rms_floor);
    std::printf("environment B %g N m s/rad, K %g N m/rad, RK4 step %g s (bound |lambda dt| <= %.3f)\n", env.B, env.K,
                env.dt, gains::kRk4Bound);
    std::printf("%5s %8s %10s %10s %6s %9s %7s %11s %9s %9s %10s %s\n", "joint", "q0", "M_jj(q0)", "M_jj_min", "K1",
                "K2", "K_d", "amplitude", "B/M", "sqrt(K/M)", "|lam|dt", "environment");
    for (int j = 0; j < n; ++j) {
      const auto& g = r.joints[j];
      std::printf("%5d %8.4f %10.5f %10.5f %6.3f %9.4f %7.3f %11.4f %9.2f %9.2f %10.4f %s%s\n", j + 1, d.q0(j), g.M_jj,
                  g.M_jj_min, g.K1, g.K2, g.Kd, g.operator_amplitude, g.B_over_M, g.omega_K, g.lambda_dt,
                  g.stiff ? "STIFF" : "ok",
                  g.kd_limited   ? "  (K_d chatter-limited, rule 3a)"
                  : g.kd_coupled ? "  (K_d lowered by the coupling, rule 3b)"
                                 : "");
    }
    const auto& p = cfg.estimator.theta0;
    const gains::Start st = gains::start(d.q0, env, p[0], p[1], p[2], r.joints);
    std::printf("start (rule 7): estimator.theta0 = [%.6g, %.6g, %.6g] (the slave's torque at rest at q0 fitted%s; B "
                "keeps the config's prior)\n",
                st.B0, st.K0, st.C0, st.K_fitted ? "" : ", K kept: all q0 equal");
    std::printf("  human.offset (hold at q0):");
    for (double h : st.hold) std::printf(" %.6g", h);
    std::printf("\n  with the config's theta0 [%g, %g, %g] instead, the target's net torque at t = 0 (N m) / acceleration (rad/s^2):",
                p[0], p[1], p[2]);
    for (std::size_t j = 0; j < st.hold.size(); ++j) std::printf(" %.3g/%.3g", st.prior_imbalance[j], st.prior_accel[j]);
    std::printf("\n");
    std::printf("switching step with the coupling, dt (|M^-1| K_d)_j along the motion (rad/s; rule 3b: <= %g):",
                gains::kChatterCoupled);
    for (const auto& g : r.joints) std::printf(" %.3g", g.switch_step);
    std::printf("\nK_d lowered by the coupling (rule 3b) on joints:");
    for (std::size_t j = 0; j < r.joints.size(); ++j)
      if (r.joints[j].kd_coupled) std::printf(" %zu", j + 1);
    std::printf("  (the disturbance these K_d cover: 3/5 K_d)\n");
    const std::vector<double> need = gains::torque_budget(model, theta, d, env, r.joints);
    std::printf("slave torque budget (rule 8), max |K q + B qdot + C| + K_d + |G| along the motion / safety.slave.tau_max (N m):");
    for (int j = 0; j < n; ++j) {
      const double cap = j < static_cast<int>(cfg.safety.slave.tau_max.size()) ? cfg.safety.slave.tau_max[j] : 0.0;
      std::printf(" %.3g/%.3g%s", need[j], cap, need[j] > cap ? "!" : "");
    }
    std::printf("\n");
    if (r.env_scale < 1.0)
      std::printf("environment stiff for RK4 at this rate: use B <= %.4g, K <= %.4g (scale %.4f) or a higher rate\n",
                  r.env_scale * env.B, r.env_scale * env.K, r.env_scale);
    else
      std::printf("environment: B %g, K %g on every joint (not stiff at this rate)\n", env.B, env.K);
    std::printf("adaptation: largest dt lambda(M^-1 Y_b Gamma Y_b^T) along the motion %.4g (bound %.2g): %s; "
                "--gamma-scale %.4g puts it at the bound\n",
                r.adapt_step, gains::kAdaptStep, r.adapt_step <= gains::kAdaptStep * (1 + 1e-9) ? "ok" : "TOO FAST",
                r.gamma_scale_for_bound);
    std::printf("%5s %7s %12s %12s\n", "base", "column", "rms(Y_b)", "gamma");
    for (std::size_t k = 0; k < r.gamma.size(); ++k)
      std::printf("%5zu %7d %12.5g %12.5g%s\n", k + 1, r.base_columns[k], r.column_rms[k], r.gamma[k],
                  r.floored[k] ? "  (below the RMS floor: hardly excited by the motion)" : "");
    std::printf("gamma:");
    for (double g : r.gamma) std::printf(" %.4g", g);
    std::printf("\n");
    return kExitOk;
  } catch (const ModelError& e) {
    std::fprintf(stderr, "arm_gains: %s: %s\n", config.c_str(), e.what());
    return kExitRuntime;
  }
}
