#pragma once
// Private: `key.path=value` overrides (from `--set`) applied to the YAML tree before reading.
#include <string>
#include <vector>

#include "config_context.hpp"
#include "config_tree.hpp"

namespace teleop::config_detail {

/// Parses each `key.path=value` (value as YAML) into ctx.overrides(). Throws ConfigError.
/// plain_values: values in the subset of config_plain_yaml.hpp without YAML::Load.
void parse_overrides(const std::vector<std::string>& texts, ParseContext& ctx, bool plain_values = false);

/// Sets every override's value in `root` (a map, or null: then it becomes one), creating
/// missing sections; later overrides win. A map value merges into an existing section key by
/// key, recursively (`channel.forward={value_s: 0.2}` is `channel.forward.value_s=0.2`); any
/// other value replaces the key's. Unknown keys are left for the strict reader to
/// report (blaming the override). Throws ConfigError if a path goes through a non-section.
void apply_overrides(ConfigNode& root, const ParseContext& ctx);

}  // namespace teleop::config_detail
