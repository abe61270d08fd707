#pragma once
// Private: one pass over the YAML text before yaml-cpp sees it, so a config that is too big,
// too deep, empty or made of several documents is refused with a message instead of costing
// seconds, memory or a stack overflow in the parser (config_limits.hpp has the caps).
#include <string>

namespace teleop::config_detail {

struct PrescanRules {
  bool allow_empty = false;  ///< a --set value may be empty ("run.name="), a file may not
};

/// Throws ConfigError(source, key, ...) when `text` is larger than kMaxConfigBytes, nests
/// deeper than kMaxConfigDepth (block indentation levels, "- " entries and flow brackets
/// together), holds more than one YAML document, or (unless allowed) holds no content at all.
/// `key` is "" for a file and the key path for a --set value (`what` then names it).
void prescan_yaml_text(const std::string& text, const std::string& source, const std::string& key,
                       const std::string& what, PrescanRules rules);

}  // namespace teleop::config_detail
