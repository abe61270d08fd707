#pragma once
// Command line shared by master_node and slave_node:
//   <node> --config FILE [--set k=v ...] --out DIR --start-at-ns N [--duration S]
//          [--arm simulated|external] [--match-timeout S] [--future-tolerance-ms MS]
//          [--rt-priority P] [--dds-config FILE] [--log-level L] [--join]
//   <node> --config FILE [--set k=v ...] [--duration S] --check-config   (checks the config, runs nothing)
// Exit codes of the nodes (teleop/exit_codes.hpp): 0 done (also after SIGINT/SIGTERM), 1 bad
// command line or config, 2 I/O or runtime error, 3 the run diverged or stopped safely after a fault, 4 DDS error or no
// external arm driver.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "teleop/config/experiment_config.hpp"
#include "teleop/exit_codes.hpp"

namespace teleop::node {

struct NodeOptions {
  std::string config_path;
  std::vector<std::string> sets;  ///< key.path=value overrides
  std::string out_dir;
  std::int64_t start_at_ns = 0;   ///< CLOCK_REALTIME ns of t = 0 (common to all processes)
  double duration_s = 0.0;        ///< > 0 overrides run.duration_s
  std::string arm = "simulated";  ///< or "external" (an arm driver over DDS)
  double match_timeout_s = 10.0;  ///< longest wait for the arm driver (and, with --join, the channel)
  double future_tolerance_ms = 20.0;
  int rt_priority = 0;            ///< > 0: SCHED_FIFO priority of the loop thread (if permitted)
  std::string dds_config;         ///< Cyclone XML; default CYCLONEDDS_URI
  std::string log_level = "info";
  bool join = false;              ///< restart into a running experiment: start in the past allowed
  bool check_config = false;      ///< --check-config: load and check the config, run nothing
  bool external_arm() const { return arm == "external"; }
};

/// Parses the command line. Returns -1 to go on, else the exit code (0 after --help).
int parse_node_options(const std::string& program, int argc, char** argv, NodeOptions& opt);
/// The experiment config with --set and --duration applied, and run.rate_hz checked against
/// what a node's loop can do (config_limits::kMaxNodeRateHz). Throws ConfigError.
ExperimentConfig load_node_config(const NodeOptions& opt);
/// Points CYCLONEDDS_URI at `path` (no-op when empty). Throws std::invalid_argument if unreadable.
void use_dds_config(const std::string& path);
/// A logger writing to stderr and to `file`, lines tagged with `name`.
std::shared_ptr<spdlog::logger> make_node_logger(const std::string& name, const std::string& file,
                                                 const std::string& level);

}  // namespace teleop::node
