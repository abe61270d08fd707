#include "config_context.hpp"

namespace teleop::config_detail {
namespace {

bool is_prefix_path(const std::string& prefix, const std::string& key) {
  return key.size() > prefix.size() && key.compare(0, prefix.size(), prefix) == 0 &&
         key[prefix.size()] == '.';
}

// Whether `value`, set at a parent of a key, sets the key at `rest` (a dotted path below it): a map
// value merges (config_overrides.hpp) and sets only the keys it holds; any other value replaces all.
bool sets_below(const ConfigNode& value, const std::string& rest) {
  if (!value.is_map()) return true;
  const auto dot = rest.find('.');
  const ConfigNode* e = value.find(rest.substr(0, dot));
  return e && (dot == std::string::npos || sets_below(*e, rest.substr(dot + 1)));
}

}  // namespace

const Override* ParseContext::override_for(const std::string& key) const {
  if (key.empty()) return nullptr;
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
    if (it->key_path == key || is_prefix_path(key, it->key_path) ||
        (is_prefix_path(it->key_path, key) && sets_below(it->value, key.substr(it->key_path.size() + 1))))
      return &*it;
  return nullptr;
}

void ParseContext::fail(const std::string& key, const std::string& detail, int line) const {
  if (const Override* o = override_for(key))
    throw ConfigError(source_, key, detail + " (from --set " + o->text + ")");
  throw ConfigError(source_, key, detail, line);
}

void ParseContext::rethrow_located(const ConfigError& e) const {
  if (e.line() > 0) throw e;
  const auto it = lines_.find(e.key_path());
  fail(e.key_path(), e.detail(), it == lines_.end() ? 0 : it->second);
}

}  // namespace teleop::config_detail
