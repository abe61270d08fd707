#include "config_plain_yaml.hpp"

#include <string_view>
#include <utility>
#include <vector>

namespace teleop::config_detail {
namespace {

bool plain_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
         c == '+' || c == '-' || c == '/' || c == '~';
}
bool key_char(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; }
bool null_word(std::string_view s) { return s == "~" || s == "null" || s == "Null" || s == "NULL"; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

YAML::Node null_node() { return YAML::Node(YAML::NodeType::Null); }  // YAML::Load's null: no tag

YAML::Node scalar(std::string_view s, const char* tag) {
  YAML::Node n{std::string(s)};
  n.SetTag(tag);
  return n;
}

// A plain scalar of the subset (letters, digits, _ . + - / ~), or a null word.
std::optional<YAML::Node> plain(std::string_view s) {
  if (s.empty() || s == "-") return std::nullopt;
  for (char c : s)
    if (!plain_char(c)) return std::nullopt;
  if (null_word(s)) return null_node();
  return scalar(s, "?");
}

std::optional<YAML::Node> flow_item(std::string_view s, std::size_t& pos);

void skip_spaces(std::string_view s, std::size_t& pos) {
  while (pos < s.size() && s[pos] == ' ') ++pos;
}

// [a, b, [c, d]] or {k: v, ...} from pos (at the bracket), on one line; pos ends past the closing one.
std::optional<YAML::Node> flow_collection(std::string_view s, std::size_t& pos) {
  const bool is_map = s[pos] == '{';
  const char close = is_map ? '}' : ']';
  YAML::Node c(is_map ? YAML::NodeType::Map : YAML::NodeType::Sequence);
  c.SetTag("?");
  c.SetStyle(YAML::EmitterStyle::Flow);
  ++pos;
  skip_spaces(s, pos);
  if (pos < s.size() && s[pos] == close) {
    ++pos;
    return c;
  }
  for (;;) {
    skip_spaces(s, pos);
    std::string_view key;
    if (is_map) {  // key: a name, then ": "
      const std::size_t start = pos;
      while (pos < s.size() && key_char(s[pos])) ++pos;
      key = s.substr(start, pos - start);
      if (key.empty() || null_word(key) || pos + 1 >= s.size() || s[pos] != ':' || s[pos + 1] != ' ') return std::nullopt;
      ++pos;
      skip_spaces(s, pos);
    }
    auto item = flow_item(s, pos);
    if (!item) return std::nullopt;
    if (is_map) c.force_insert(scalar(key, "?"), *item);
    else c.push_back(*item);
    skip_spaces(s, pos);
    if (pos >= s.size()) return std::nullopt;
    if (s[pos] == close) {
      ++pos;
      return c;
    }
    if (s[pos] != ',') return std::nullopt;
    ++pos;
  }
}

std::optional<YAML::Node> flow_item(std::string_view s, std::size_t& pos) {
  if (pos >= s.size()) return std::nullopt;
  if (s[pos] == '[' || s[pos] == '{') return flow_collection(s, pos);
  const std::size_t start = pos;
  while (pos < s.size() && plain_char(s[pos])) ++pos;
  return plain(s.substr(start, pos - start));
}

// A value after "key:" (comment removed, trimmed, not empty).
std::optional<YAML::Node> value(std::string_view v) {
  if (v.front() == '"') {
    const std::size_t close = v.find('"', 1);
    if (close != v.size() - 1) return std::nullopt;
    const std::string_view inner = v.substr(1, close - 1);
    for (char c : inner)
      if (c < 0x20 || c > 0x7e || c == '\\') return std::nullopt;  // escapes, non-ASCII: YAML::Load
    return scalar(inner, "!");
  }
  if (v.front() == '[' || v.front() == '{') {
    std::size_t pos = 0;
    auto c = flow_collection(v, pos);
    if (!c || pos != v.size()) return std::nullopt;
    return c;
  }
  return plain(v);
}

// The text before a comment (a '#' after a space, outside a "string"), trimmed.
std::string_view strip_comment(std::string_view v) {
  bool quoted = false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == '"') quoted = !quoted;
    if (!quoted && v[i] == '#' && (i == 0 || v[i - 1] == ' ')) return trim(v.substr(0, i));
  }
  return trim(v);
}

// Tabs, CR, control bytes: YAML::Load. Non-ASCII bytes pass only inside comments (keys and
// values refuse them).
bool clean(std::string_view text) {
  for (char c : text)
    if ((c >= 0 && c < 0x20 && c != '\n') || c == 0x7f) return false;
  return true;
}

YAML::Node block_map() {
  YAML::Node m(YAML::NodeType::Map);
  m.SetTag("?");
  m.SetStyle(YAML::EmitterStyle::Block);
  return m;
}

}  // namespace

std::optional<YAML::Node> parse_plain_yaml(const std::string& text) {
  if (!clean(text)) return std::nullopt;
  struct Level {
    int indent;
    YAML::Node map;
  };
  std::vector<Level> open;
  // A key whose value was empty: a map if the next line is deeper, else null.
  bool pending = false;
  int pending_indent = 0;
  std::string_view pending_key;
  const std::string_view all(text);
  for (std::size_t pos = 0; pos <= all.size();) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    const std::string_view line = all.substr(pos, eol - pos);
    pos = eol + 1;
    std::size_t ind = 0;
    while (ind < line.size() && line[ind] == ' ') ++ind;
    const std::string_view rest = line.substr(ind);
    if (rest.empty() || rest.front() == '#') continue;
    const int indent = static_cast<int>(ind);
    if (pending) {
      if (indent > pending_indent) {
        YAML::Node child = block_map();
        open.back().map.force_insert(scalar(pending_key, "?"), child);
        open.push_back({indent, child});
      } else {
        open.back().map.force_insert(scalar(pending_key, "?"), null_node());
      }
      pending = false;
    }
    if (open.empty()) open.push_back({indent, block_map()});
    while (open.size() > 1 && open.back().indent > indent) open.pop_back();
    if (open.back().indent != indent) return std::nullopt;  // not a level that is open (or above the root)
    std::size_t k = 0;
    while (k < rest.size() && key_char(rest[k])) ++k;
    if (k == 0 || k >= rest.size() || rest[k] != ':' || (k + 1 < rest.size() && rest[k + 1] != ' '))
      return std::nullopt;
    const std::string_view key = rest.substr(0, k);
    if (null_word(key)) return std::nullopt;
    const std::string_view v = strip_comment(rest.substr(k + 1));
    if (v.empty()) {
      pending = true;
      pending_indent = indent;
      pending_key = key;
      continue;
    }
    auto node = value(v);
    if (!node) return std::nullopt;
    open.back().map.force_insert(scalar(key, "?"), *node);
  }
  if (open.empty()) return std::nullopt;
  if (pending) open.back().map.force_insert(scalar(pending_key, "?"), null_node());
  return open.front().map;
}

std::optional<YAML::Node> parse_plain_yaml_value(const std::string& text) {
  if (!clean(text) || text.find('\n') != std::string::npos) return std::nullopt;
  const std::string_view v = strip_comment(text);
  if (v.empty()) return std::nullopt;
  return value(v);
}

}  // namespace teleop::config_detail
