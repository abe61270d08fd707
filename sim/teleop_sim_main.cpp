// teleop_sim: the closed loop (master, delay channel, slave) in one process, deterministic for a seed.
//   teleop_sim --config FILE [--set key.path=value ...] [--duration S] [--seed N] --out DIR
// Exit codes (teleop/exit_codes.hpp): 0 ok, 1 bad command line or config, 2 I/O error, 3 the run
// diverged or a side stopped safely after a fault.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <unistd.h>

#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/sim/closed_loop_sim.hpp"
#include "teleop/sim/result_table.hpp"
#include "teleop/util/cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{"teleop_sim: in-process simulation of delayed bilateral teleoperation (master, channel, slave)"};
  std::string config_path, out_dir;
  std::vector<std::string> sets;
  double duration = 0.0;
  std::uint64_t seed = 0;
  bool quiet = false;
  app.add_option("--config", config_path, "experiment YAML (e.g. config/case1_sine.yaml)")->required();
  app.add_option("--set", sets, "override a config key: key.path=value (YAML value), repeatable");
  auto* duration_opt = app.add_option("--duration", duration, "override run.duration_s (s)")
                           ->check(teleop::cli::number_in(0.0, teleop::config_limits::kMaxDurationS, true));
  auto* seed_opt = app.add_option("--seed", seed, "override run.seed (64-bit unsigned)")
                       ->transform(teleop::cli::unsigned64());
  app.add_option("--out", out_dir, "output folder (telemetry.csv, summary.json, config.yaml)")->required();
  app.add_flag("--quiet", quiet, "no progress line");
  if (const int rc = teleop::cli::parse(app, "teleop_sim", argc, argv); rc >= 0) return rc;

  // An option and a --set of its key: refused, one of them would be dropped.
  for (const auto& [opt, key] : {std::pair{duration_opt, "run.duration_s"}, std::pair{seed_opt, "run.seed"}}) {
    const std::string conflict = opt->count() > 0 ? teleop::option_conflict(opt->get_name(), key, sets) : "";
    if (!conflict.empty()) {
      teleop::cli::print_usage_error("teleop_sim", conflict);
      return teleop::kExitUsage;
    }
  }
  sets = teleop::overrides_with_duration(std::move(sets), duration);  // 0: not given
  if (seed_opt->count() > 0) sets.push_back("run.seed=" + std::to_string(seed));
  teleop::ExperimentConfig cfg;
  try {
    cfg = teleop::load_experiment_config(config_path, sets);
  } catch (const teleop::ConfigError& e) {
    std::fprintf(stderr, "teleop_sim: config error: %s\n", e.what());
    return teleop::kExitUsage;
  }

  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "teleop_sim: cannot create output folder %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return teleop::kExitRuntime;
  }
  try {
    std::ofstream(fs::path(out_dir) / "config.yaml") << teleop::to_yaml(cfg);
    teleop::ClosedLoopSim sim(cfg);
    // The rows are formatted and written by the writer's thread while the loop runs.
    teleop::TelemetryWriter telemetry((fs::path(out_dir) / "telemetry.csv").string(), teleop::TelemetrySide::kBoth,
                                      sim.joints(), sim.params(), teleop::TelemetryWriter::Formatting::kBackground);
    const auto t0 = std::chrono::steady_clock::now();
    // One progress line, updated in place on a terminal; on a pipe or file, a line every 10 %.
    const bool show_progress = !quiet && cfg.run.duration_s >= 5.0;
    const bool tty = isatty(fileno(stderr));
    int last_decile = -1;
    sim.run(&telemetry, [&](double t) {
      if (!show_progress) return;
      const int decile = static_cast<int>(10.0 * t / cfg.run.duration_s);
      if (!tty && decile == last_decile) return;
      last_decile = decile;
      const auto& r = sim.last_record();
      std::fprintf(stderr, "%s  t = %7.1f / %.1f s   e_ps = [% .2e, % .2e]   theta_ext_hat = [%.2f, %.1f, %.3f]%s",
                   tty ? "\r" : "", t, cfg.run.duration_s, r.e_ps[0], r.e_ps[1], r.theta_ext_hat[0],
                   r.theta_ext_hat[1], r.theta_ext_hat[2], tty ? "   " : "\n");
    });
    if (show_progress && tty) std::fprintf(stderr, "\n");
    telemetry.close();  // every row written (throws on a write error)
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json summary = sim.summary();
    summary["name"] = cfg.run.name;
    summary["config"] = cfg.source_file;
    summary["wall_s"] = wall;
    summary["realtime_factor"] = wall > 0.0 ? nlohmann::json(sim.t() / wall) : nlohmann::json(nullptr);
    std::ofstream(fs::path(out_dir) / "summary.json") << summary.dump(2) << "\n";
    std::cout << teleop::format_result_table(summary);
    std::cout << "output: " << fs::path(out_dir).string() << "/{telemetry.csv,summary.json,config.yaml}\n";
    if (sim.diverged()) {
      std::fprintf(stderr, "teleop_sim: DIVERGED: %s\n", sim.divergence().c_str());
      return teleop::kExitFault;
    }
    if (sim.faulted()) {  // a safe stop (joint limit, stale state): the side held to the end
      std::fprintf(stderr, "teleop_sim: FAULT (safe stop): %s\n", sim.fault().c_str());
      return teleop::kExitFault;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop_sim: error: %s\n", e.what());
    return teleop::kExitRuntime;
  }
  return teleop::kExitOk;
}
