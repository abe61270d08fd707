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

using Kind = ConfigNode::Kind;

ConfigNode node(Kind kind, int line) {
  ConfigNode n;
  n.kind = kind;
  n.line = line;
  return n;
}

ConfigNode scalar(std::string_view s, bool quoted, int line) {
  ConfigNode n = node(Kind::kScalar, line);
  n.quoted = quoted;
  n.text.assign(s.data(), s.size());
  return n;
}

// `value` as the entry `key` of a map.
void add_entry(ConfigNode& map, std::string_view key, int key_line, ConfigNode value) {
  value.key.assign(key.data(), key.size());
  value.key_line = key_line;
  map.children.push_back(std::move(value));
}

// A plain scalar of the subset (letters, digits, _ . + - / ~), or a null word.
bool plain(std::string_view s, int line, ConfigNode& out) {
  if (s.empty() || s == "-") return false;
  for (char c : s)
    if (!plain_char(c)) return false;
  out = null_word(s) ? node(Kind::kNull, line) : scalar(s, false, line);
  return true;
}

bool flow_item(std::string_view s, std::size_t& pos, int line, ConfigNode& out);

void skip_spaces(std::string_view s, std::size_t& pos) {
  while (pos < s.size() && s[pos] == ' ') ++pos;
}

// [a, b, [c, d]] or {k: v, ...} from pos (at the bracket), on one line; pos ends past the closing one.
bool flow_collection(std::string_view s, std::size_t& pos, int line, ConfigNode& c) {
  const bool is_map = s[pos] == '{';
  const char close = is_map ? '}' : ']';
  c = node(is_map ? Kind::kMap : Kind::kSequence, line);
  ++pos;
  skip_spaces(s, pos);
  if (pos < s.size() && s[pos] == close) {
    ++pos;
    return true;
  }
  for (;;) {
    skip_spaces(s, pos);
    std::string_view key;
    if (is_map) {  // key: a name, then ": "
      const std::size_t start = pos;
      while (pos < s.size() && key_char(s[pos])) ++pos;
      key = s.substr(start, pos - start);
      if (key.empty() || null_word(key) || pos + 1 >= s.size() || s[pos] != ':' || s[pos + 1] != ' ') return false;
      ++pos;
      skip_spaces(s, pos);
    }
    ConfigNode item;
    if (!flow_item(s, pos, line, item)) return false;
    if (is_map) add_entry(c, key, line, std::move(item));
    else c.children.push_back(std::move(item));
    skip_spaces(s, pos);
    if (pos >= s.size()) return false;
    if (s[pos] == close) {
      ++pos;
      return true;
    }
    if (s[pos] != ',') return false;
    ++pos;
  }
}

bool flow_item(std::string_view s, std::size_t& pos, int line, ConfigNode& out) {
  if (pos >= s.size()) return false;
  if (s[pos] == '[' || s[pos] == '{') return flow_collection(s, pos, line, out);
  const std::size_t start = pos;
  while (pos < s.size() && plain_char(s[pos])) ++pos;
  return plain(s.substr(start, pos - start), line, out);
}

// A value after "key:" (comment removed, trimmed, not empty).
bool value(std::string_view v, int line, ConfigNode& out) {
  if (v.front() == '"') {
    const std::size_t close = v.find('"', 1);
    if (close != v.size() - 1) return false;
    const std::string_view inner = v.substr(1, close - 1);
    for (char c : inner)
      if (c < 0x20 || c > 0x7e || c == '\\') return false;  // escapes, non-ASCII: YAML::Load
    out = scalar(inner, true, line);
    return true;
  }
  if (v.front() == '[' || v.front() == '{') {
    std::size_t pos = 0;
    return flow_collection(v, pos, line, out) && pos == v.size();
  }
  return plain(v, line, out);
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

}  // namespace

std::optional<ConfigNode> parse_plain_yaml(const std::string& text) {
  if (!clean(text)) return std::nullopt;
  ConfigNode root = node(Kind::kMap, 0);
  struct Level {
    int indent;
    ConfigNode* map;  // the deepest open map is the last; only it grows, so the others stay put
  };
  std::vector<Level> open;
  // A key whose value was empty: a map if the next line is deeper, else null.
  bool pending = false;
  int pending_indent = 0, pending_line = 0;
  std::string_view pending_key;
  const std::string_view all(text);
  int line_no = 0;
  for (std::size_t pos = 0; pos <= all.size();) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    const std::string_view line = all.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    std::size_t ind = 0;
    while (ind < line.size() && line[ind] == ' ') ++ind;
    const std::string_view rest = line.substr(ind);
    if (rest.empty() || rest.front() == '#') continue;
    const int indent = static_cast<int>(ind);
    if (pending) {
      ConfigNode& parent = *open.back().map;
      if (indent > pending_indent) {  // a block map, marked (as YAML::Load marks it) at its first key
        add_entry(parent, pending_key, pending_line, node(Kind::kMap, line_no));
        open.push_back({indent, &parent.children.back()});
      } else {
        add_entry(parent, pending_key, pending_line, node(Kind::kNull, pending_line));
      }
      pending = false;
    }
    if (open.empty()) {
      root.line = line_no;
      open.push_back({indent, &root});
    }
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
      pending_line = line_no;
      pending_key = key;
      continue;
    }
    ConfigNode n;
    if (!value(v, line_no, n)) return std::nullopt;
    add_entry(*open.back().map, key, line_no, std::move(n));
  }
  if (open.empty()) return std::nullopt;
  if (pending) add_entry(*open.back().map, pending_key, pending_line, node(Kind::kNull, pending_line));
  return root;
}

std::optional<ConfigNode> parse_plain_yaml_value(const std::string& text) {
  if (!clean(text) || text.find('\n') != std::string::npos) return std::nullopt;
  const std::string_view v = strip_comment(text);
  if (v.empty()) return std::nullopt;
  ConfigNode n;
  if (!value(v, 0, n)) return std::nullopt;
  return n;
}

}  // namespace teleop::config_detail
