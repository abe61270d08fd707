#pragma once
// Private: a parser for the YAML the configs are written in (block maps of plain keys, plain
// scalars, "double-quoted" strings without escapes, one-line [flow, [lists]] and {flow: maps}, comments), building
// the tree YAML::Load builds (types, tags "?" / "!", styles, order, duplicate keys) without its
// regex scanner (~1000 instructions a byte). Anything else, even valid YAML, gives nullopt, and
// the caller uses YAML::Load. The nodes carry no marks (line numbers): the loader reads a config
// through this tree and, if that raises a ConfigError, again through YAML::Load for the message.
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

namespace teleop::config_detail {

/// The document's root map, or nullopt outside the subset (or for an empty document).
std::optional<YAML::Node> parse_plain_yaml(const std::string& text);
/// One value (an override's text: a scalar or a flow list), or nullopt outside the subset.
std::optional<YAML::Node> parse_plain_yaml_value(const std::string& text);

}  // namespace teleop::config_detail
