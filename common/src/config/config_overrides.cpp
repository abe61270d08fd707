#include "config_overrides.hpp"

#include <algorithm>
#include <cctype>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "config_plain_yaml.hpp"
#include "config_prescan.hpp"

namespace teleop::config_detail {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> split_path(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

bool valid_segment(const std::string& s) {
  if (s.empty()) return false;
  for (char ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') return false;
  return true;
}

// A map's entry `key` (its first, as yaml-cpp's operator[] finds it), appended (no line) if absent.
ConfigNode& entry(ConfigNode& map, const std::string& key) {
  if (ConfigNode* e = map.find(key)) return *e;
  ConfigNode e;
  e.key = key;
  map.children.push_back(std::move(e));
  return map.children.back();
}

// Sets `value` at `target`: a map into a section key by key, recursively (as a --set of each key
// would), so the section's other keys stay; anything else (scalar, list, null) replaces it. The
// entry keeps its key and key line. A key twice in `value` is appended twice, for the reader's
// duplicate-key error.
void set_value(ConfigNode& target, const ConfigNode& value) {
  if (target.is_map() && value.is_map()) {
    std::vector<std::string> seen;
    for (const ConfigNode& e : value.children) {
      if (std::find(seen.begin(), seen.end(), e.key) != seen.end()) {
        target.children.push_back(e);
        continue;
      }
      seen.push_back(e.key);
      set_value(entry(target, e.key), e);
    }
    return;
  }
  std::string key = std::move(target.key);
  const int key_line = target.key_line;
  target = value;
  target.key = std::move(key);
  target.key_line = key_line;
}

}  // namespace

void parse_overrides(const std::vector<std::string>& texts, ParseContext& ctx, bool plain_values) {
  for (const std::string& text : texts) {
    const auto eq = text.find('=');
    if (eq == std::string::npos)
      throw ConfigError(ctx.source(), "", "override '" + text + "' must look like key.path=value");
    Override o;
    o.key_path = trim(text.substr(0, eq));
    o.text = text;
    for (const std::string& seg : split_path(o.key_path))
      if (!valid_segment(seg))
        throw ConfigError(ctx.source(), o.key_path,
                          "override '" + text + "': the key must be dot-separated names like master.K1");
    const std::string value_text = text.substr(eq + 1);
    prescan_yaml_text(value_text, ctx.source(), o.key_path, "override '" + text.substr(0, 60) + "': the value ",
                      {/*allow_empty=*/true});
    std::optional<ConfigNode> plain;
    if (plain_values) plain = parse_plain_yaml_value(value_text);
    try {
      o.value = plain ? std::move(*plain) : from_yaml(YAML::Load(value_text), yaml_node_cap(value_text.size()));
    } catch (const TooManyYamlNodes& e) {
      throw ConfigError(ctx.source(), o.key_path,
                        "override '" + text.substr(0, 60) + "': the value " + too_many_nodes_message(e.cap, value_text.size()));
    } catch (const YAML::Exception& e) {
      throw ConfigError(ctx.source(), o.key_path,
                        "override '" + text + "': the value is not valid YAML (" + e.msg + ")");
    }
    ctx.overrides().push_back(std::move(o));
  }
}

void apply_overrides(ConfigNode& root, const ParseContext& ctx) {
  const auto& overrides = ctx.overrides();
  if (overrides.empty()) return;
  if (root.is_null()) root.kind = ConfigNode::Kind::kMap;
  if (!root.is_map()) throw ConfigError(ctx.source(), "", "the top level must be a map of sections");
  for (const Override& o : overrides) {
    const auto parts = split_path(o.key_path);
    ConfigNode* cur = &root;
    std::string path;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      path += (i ? "." : "") + parts[i];
      ConfigNode& child = entry(*cur, parts[i]);
      if (child.is_null()) {  // absent or empty: a new section (no line: the override's)
        child.kind = ConfigNode::Kind::kMap;
        child.line = 0;
      } else if (!child.is_map()) {
        throw ConfigError(ctx.source(), path,
                          "is not a section, cannot set " + o.key_path + " (from --set " + o.text + ")");
      }
      cur = &child;
    }
    set_value(entry(*cur, parts.back()), o.value);
  }
}

}  // namespace teleop::config_detail
