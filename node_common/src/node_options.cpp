#include "teleop/node/node_options.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/util/cli.hpp"

namespace teleop::node {

int parse_node_options(const std::string& program, int argc, char** argv, NodeOptions& opt) {
  CLI::App app{program + ": one side of the distributed teleoperation runtime (reads the experiment YAML, "
                         "runs its control loop at run.rate_hz over DDS)"};
  app.add_option("--config", opt.config_path, "experiment YAML (e.g. config/case1_sine.yaml)")->required();
  app.add_option("--set", opt.sets, "override a config key: key.path=value (YAML value), repeatable");
  // --check-config only loads and checks the config (the launchers, before starting anything).
  const bool check_only = std::any_of(argv + 1, argv + argc, [](const char* a) { return std::string(a) == "--check-config"; });
  app.add_flag("--check-config", opt.check_config,
               "only load and check the config (with --set, --duration) as a run would, then exit 0 or 1; starts nothing");
  app.add_option("--out", opt.out_dir, "output folder (telemetry.csv, summary.json, config.yaml, log)")->required(!check_only);
  app.add_option("--start-at-ns", opt.start_at_ns, "common experiment start, CLOCK_REALTIME ns (date +%s%N)")
      ->required(!check_only)
      ->transform(cli::integer_in(1, std::numeric_limits<std::int64_t>::max()));
  app.add_option("--duration", opt.duration_s, "override run.duration_s (s)")
      ->check(cli::number_in(0.0, config_limits::kMaxDurationS, true));
  app.add_option("--arm", opt.arm, "simulated (built-in plant) or external (arm driver over DDS)")
      ->check(CLI::IsMember({"simulated", "external"}))
      ->capture_default_str();
  app.add_option("--match-timeout", opt.match_timeout_s, "longest wait for the arm driver, and with --join for the channel (s); otherwise the channel is awaited until the start")
      ->check(cli::number_in(0.0, 3600.0, true))
      ->capture_default_str();
  app.add_option("--future-tolerance-ms", opt.future_tolerance_ms,
                 "accept source stamps up to this far in the future (clock offset between hosts)")
      ->check(cli::number_in(0.0, 10000.0))
      ->capture_default_str();
  app.add_option("--rt-priority", opt.rt_priority, "SCHED_FIFO priority of the control loop (0: normal)")
      ->transform(cli::integer_in(0, 99))
      ->capture_default_str();
  app.add_option("--dds-config", opt.dds_config, "Cyclone DDS XML file (default: CYCLONEDDS_URI)");
  app.add_option("--log-level", opt.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  app.add_flag("--join", opt.join,
               "join a running experiment (a restart with the same --start-at-ns): the start may lie in the past, "
               "the loop starts at tick ceil(now / dt), the arm from its configured initial state");
  if (const int rc = cli::parse(app, program, argc, argv); rc >= 0) return rc;
  // --duration and a --set of run.duration_s: refused, one of them would be dropped.
  if (opt.duration_s > 0.0) {
    if (const std::string conflict = option_conflict("--duration", "run.duration_s", opt.sets); !conflict.empty()) {
      cli::print_usage_error(program, conflict);
      return kExitUsage;
    }
  }
  return -1;
}

ExperimentConfig load_node_config(const NodeOptions& opt) {
  return load_experiment_config(opt.config_path, overrides_with_duration(opt.sets, opt.duration_s),
                                [](const ExperimentConfig& cfg) {
                                  check_rate_at_most(cfg, config_limits::kMaxNodeRateHz, "a node's control loop");
                                });
}

void use_dds_config(const std::string& path) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  if (ec || !fs::is_regular_file(abs)) throw std::invalid_argument("--dds-config '" + path + "' is not a readable file");
  setenv("CYCLONEDDS_URI", ("file://" + abs.string()).c_str(), 1);
}

std::shared_ptr<spdlog::logger> make_node_logger(const std::string& name, const std::string& file,
                                                 const std::string& level) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto log_file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(file, true);
  auto logger = std::make_shared<spdlog::logger>(name, spdlog::sinks_init_list{console, log_file});
  logger->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%l] %v");
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  return logger;
}

}  // namespace teleop::node
