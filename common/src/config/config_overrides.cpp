#include "config_overrides.hpp"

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
      o.value = plain ? std::move(*plain) : from_yaml(YAML::Load(value_text));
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
  // A map's entry `key` (its first, as yaml-cpp's operator[] finds it), appended (no line) if absent.
  const auto entry = [](ConfigNode& map, const std::string& key) -> ConfigNode& {
    if (ConfigNode* e = map.find(key)) return *e;
    ConfigNode e;
    e.key = key;
    map.children.push_back(std::move(e));
    return map.children.back();
  };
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
    ConfigNode& target = entry(*cur, parts.back());
    std::string key = std::move(target.key);  // the entry keeps its key and key line, takes the value
    const int key_line = target.key_line;
    target = o.value;
    target.key = std::move(key);
    target.key_line = key_line;
  }
}

}  // namespace teleop::config_detail
