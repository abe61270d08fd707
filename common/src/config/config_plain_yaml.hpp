#pragma once
// Private: a parser for the YAML the configs are written in (block maps of plain keys, plain
// scalars, "double-quoted" strings without escapes, one-line [flow, [lists]] and {flow: maps}, comments), building
// the tree from_yaml(YAML::Load(text)) gives (kinds, quoted or not, order, duplicate keys, the lines of
// keys and values) without yaml-cpp's regex scanner (~1000 instructions a byte) and its reference-counted
// nodes. Anything else, even valid YAML, gives nullopt, and the caller uses YAML::Load. The loader
// reads a config through this tree and, if that raises a ConfigError, again through YAML::Load, so a
// message is always the one yaml-cpp's tree gives.
#include <optional>
#include <string>

#include "config_tree.hpp"

namespace teleop::config_detail {

/// The document's root map, or nullopt outside the subset (or for an empty document).
std::optional<ConfigNode> parse_plain_yaml(const std::string& text);
/// One value (an override's text: a scalar or a flow list; lines 0), or nullopt outside the subset.
std::optional<ConfigNode> parse_plain_yaml_value(const std::string& text);

}  // namespace teleop::config_detail
