#pragma once
// Strict YAML loader, validator and dumper for ExperimentConfig (experiment_config.hpp).
// Layout and every key: config/README.md. Unknown keys, wrong types and out-of-range values
// are errors naming the file and the full key path.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "teleop/config/experiment_config.hpp"

namespace teleop {

/// A configuration problem. what() reads like
/// `config/case1.yaml: estimator.min: must be <= estimator.max element-wise (got min[1]=300 > max[1]=200)`,
/// with `:<line>` after the file name when the line is known (`config/case1.yaml:12: estimator.min: ...`).
class ConfigError : public std::runtime_error {
 public:
  /// `line` is the 1-based line in `file` the key was read from, 0 when unknown.
  ConfigError(std::string file, std::string key_path, std::string detail, int line = 0);

  const std::string& file() const { return file_; }          ///< the YAML file (or source name)
  const std::string& key_path() const { return key_path_; }  ///< e.g. "estimator.min"; "" = whole file
  const std::string& detail() const { return detail_; }      ///< what is wrong, without file and key
  int line() const { return line_; }

 private:
  std::string file_, key_path_, detail_;
  int line_;
};

/// A check a program adds after validate() (e.g. its loop's rate bound). It throws ConfigError
/// naming the key; the loader adds the file line, or the --set that gave the key.
using ExtraCheck = std::function<void(const ExperimentConfig&)>;

/// Reads and validates `path`. The text is refused before parsing when it is empty (or only
/// comments), larger than config_limits::kMaxConfigBytes, nested deeper than kMaxConfigDepth,
/// or holds more than one YAML document. `overrides` are `key.path=value` strings (e.g. from `--set`);
/// the value is parsed as YAML (`master.K1=[2,2]`, `run.seed=7`, `master.theta_hat0=null`)
/// and replaces the file's value before validation. Relative CSV paths (human.csv_path,
/// channel.*.trace_path) resolve against the YAML file's directory, or against the current
/// directory when they come from an override; the loader stores them absolute and reads them
/// into csv_t/csv_tau and trace_t/trace_delay. Throws ConfigError.
ExperimentConfig load_experiment_config(const std::string& path,
                                        const std::vector<std::string>& overrides = {},
                                        const ExtraCheck& extra_check = {});

/// As load_experiment_config, from YAML text; `source_name` is used in messages, as
/// source_file, and (its directory) as the base for relative CSV paths.
ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& source_name,
                                         const std::vector<std::string>& overrides = {},
                                         const ExtraCheck& extra_check = {});

/// Range and consistency checks of a config (also one built in code). The file named in
/// errors is cfg.source_file (or "<config>"). Throws ConfigError.
void validate(const ExperimentConfig& cfg);

/// Throws ConfigError on run.rate_hz unless it is <= max_rate_hz; `what` names the loop in the
/// message ("a node's control loop").
void check_rate_at_most(const ExperimentConfig& cfg, double max_rate_hz, const std::string& what);

/// For a command-line option that stands for a key (--duration: run.duration_s): "" unless one of
/// `overrides` (`key.path=value`, as above) sets `key` too (by its path, or in a section's map
/// value), else the usage error naming both. Malformed overrides are left to the loader.
std::string option_conflict(const std::string& option, const std::string& key,
                            const std::vector<std::string>& overrides);

/// `overrides` with a program's --duration S appended as the override it stands for,
/// `run.duration_s=S` (nothing appended when duration_s is 0: the option was not given), so the
/// loader checks S as it checks the key: whole periods, the final window, and the settings that
/// would never take effect in a run of S (a minimum delay at or above it, an outage or a human
/// step at or after its end, a trace outside it). Every program with --duration loads through
/// this (the nodes, channel_shaper, fake_arm_driver, teleop_sim); option_conflict first refuses a
/// --set of run.duration_s next to it.
std::vector<std::string> overrides_with_duration(std::vector<std::string> overrides, double duration_s);

/// The fully resolved config as YAML, in the layout the loader reads. Every key is written
/// (theta_hat0 / target.theta as null when not set); CSV data is not inlined, its absolute
/// path is. parse_experiment_config(to_yaml(c), c.source_file) reproduces c.
std::string to_yaml(const ExperimentConfig& cfg);
/// to_yaml's text from yaml-cpp's emitter. to_yaml builds the same text directly when the config
/// holds only plain names, numbers and printable ASCII strings, and calls this otherwise.
std::string to_yaml_emitter(const ExperimentConfig& cfg);

}  // namespace teleop
