#pragma once
// Private: strict YAML -> ExperimentConfig (types, list lengths, unknown and duplicate keys).
// Range checks are validate()'s job (config_validate.cpp).
#include "config_context.hpp"
#include "config_tree.hpp"
#include "teleop/config/experiment_config.hpp"

namespace teleop::config_detail {

/// Reads every key of `root` into `cfg`; keys not present keep cfg's values. Records the line
/// of every key read in `ctx`. Throws ConfigError naming the key path.
void read_experiment(const ConfigNode& root, ParseContext& ctx, ExperimentConfig& cfg);

}  // namespace teleop::config_detail
