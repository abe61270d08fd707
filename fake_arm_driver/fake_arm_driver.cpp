// fake_arm_driver: the simulated arm of one side as an external process over DDS, so the nodes'
// `--arm external` path can be run and tested without hardware (contract: master_node/README.md).
//   fake_arm_driver --config FILE [--set k=v ...] --side master|slave --start-at-ns N
//                   [--duration S] [--command-deadline F] [--rt-priority P] [--out DIR] [--dds-config FILE]
#include <cstdint>
#include <limits>

#include "driver_run.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/config/config_limits.hpp"
#include "teleop/util/cli.hpp"

int main(int argc, char** argv) {
  teleop::fake_arm::DriverOptions opt;
  CLI::App app{"fake_arm_driver: a SimulatedArm published as an external arm driver over DDS"};
  app.add_option("--config", opt.config_path, "experiment YAML")->required();
  app.add_option("--set", opt.sets, "override a config key: key.path=value, repeatable");
  app.add_option("--side", opt.side, "which arm: master (human attached) or slave (environment attached)")
      ->required()
      ->check(CLI::IsMember({"master", "slave"}));
  app.add_option("--start-at-ns", opt.start_at_ns, "common experiment start, CLOCK_REALTIME ns")
      ->required()
      ->transform(teleop::cli::integer_in(1, std::numeric_limits<std::int64_t>::max()));
  app.add_option("--duration", opt.duration_s, "override run.duration_s (s)")
      ->check(teleop::cli::number_in(0.0, teleop::config_limits::kMaxDurationS, true));
  app.add_option("--command-deadline", opt.command_deadline,
                 "tick k waits for the command of t_k at most this many periods after t_k")
      ->check(teleop::cli::number_in(0.05, 0.95))
      ->capture_default_str();
  app.add_option("--rt-priority", opt.rt_priority, "SCHED_FIFO priority of the driver's loop (0: normal)")
      ->transform(teleop::cli::integer_in(0, 99))
      ->capture_default_str();
  app.add_option("--out", opt.out_dir, "folder for summary.json (optional)");
  app.add_option("--dds-config", opt.dds_config, "Cyclone DDS XML file (default: CYCLONEDDS_URI)");
  if (const int rc = teleop::cli::parse(app, "fake_arm_driver", argc, argv); rc >= 0) return rc;
  if (const std::string conflict =
          opt.duration_s > 0.0 ? teleop::option_conflict("--duration", "run.duration_s", opt.sets) : "";
      !conflict.empty()) {  // one of them would be dropped
    teleop::cli::print_usage_error("fake_arm_driver", conflict);
    return teleop::kExitUsage;
  }
  return teleop::fake_arm::run_driver(opt);
}
