#include "config_reader.hpp"

#include "config_external.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config_schema.hpp"
#include "config_text.hpp"
#include "teleop/config/arm_size.hpp"
#include "teleop/util/decimal_number.hpp"

namespace teleop::config_detail {
namespace {

using Node = ConfigNode;

const char* kind_name(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kSequence: return "a list";
    case Node::Kind::kMap: return "a map";
    case Node::Kind::kNull: return "an empty value";
    default: return "a scalar";
  }
}

// A scalar written in quotes (or tagged !!str) is a string, even if it looks like a number.
bool is_explicit_string(const Node& n) { return n.quoted; }

// The booleans the docs name, true and false (YAML 1.2's core schema); YAML 1.1's y, yes, on, off ...
// (which yaml-cpp would decode) are refused, so `enabled: no` is not read as a boolean by accident.
bool decode_bool(const std::string& s, bool& out) {
  if (s != "true" && s != "false") return false;
  out = s == "true";
  return true;
}

// A tag as the user wrote it: !!int for yaml-cpp's tag:yaml.org,2002:int.
std::string written_tag(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  return tag.compare(0, core.size(), core) == 0 ? "!!" + tag.substr(core.size()) : tag;
}

// The first node with an explicit YAML tag in n and its list elements (nested lists: outage), or nullptr.
// Maps are not searched: each of their entries is looked up by itself.
const ConfigNode* tagged_node(const ConfigNode& n) {
  if (!n.tag.empty()) return &n;
  if (n.is_sequence())
    for (const ConfigNode& e : n.children)
      if (const ConfigNode* t = tagged_node(e)) return t;
  return nullptr;
}

/// Walks the schema over a YAML map tree. One frame per open section.
class YamlReader {
 public:
  /// `cfg` is the config being read: its arm section and controller type come before any list sized by them.
  YamlReader(ParseContext& ctx, const Node& root, ExperimentConfig& cfg)
      : ctx_(ctx), arm_(cfg.arm), controller_(cfg.controller), arm_mut_(cfg.arm) {
    if (!root.is_null() && !root.is_map())
      ctx_.fail("", std::string("the top level must be a map of sections (run, arm, ...), got ") +
                        kind_name(root), root.line);
    push("", root.is_map() ? &root : nullptr);
  }

  void finish() { pop(); }

  template <class Body>
  void section(const char* key, Body&& body) {
    const Node* n = lookup(key);
    const std::string path = child_path(key);
    const Node* map = nullptr;  // absent or empty section: visit with no entries, keeping defaults
    if (n && !n->is_null()) {
      if (!n->is_map()) fail(path, std::string("expected a section (a map of keys), got ") + kind_name(*n), *n);
      map = n;
    }
    push(path, map);
    body();
    pop();
    // arm.model urdf: the chain gives n and P, so it is loaded (path made absolute) before any list is sized.
    if (frames_.size() == 1 && std::string(key) == "arm") check_urdf_arm(arm_mut_, ctx_);
  }

  void field(const char* key, std::string& out) {
    if (const Node* n = lookup(key)) {
      if (n->is_null()) {
        out.clear();
      } else if (!n->is_scalar()) {
        fail(child_path(key), std::string("expected a string, got ") + kind_name(*n), *n);
      } else {
        out = n->text;
      }
    }
  }

  void field(const char* key, double& out) {
    if (const Node* n = lookup(key)) out = to_double(child_path(key), *n, "");
  }

  void field(const char* key, bool& out) {
    const Node* n = lookup(key);
    if (!n) return;
    const std::string path = child_path(key);
    if (!n->is_scalar() || is_explicit_string(*n) || !decode_bool(n->text, out))
      fail(path, "expected true or false, got " + describe(*n), *n);
  }

  void field(const char* key, std::uint64_t& out) {
    const Node* n = lookup(key);
    if (!n) return;
    const std::string path = child_path(key);
    const std::string s = integer_text(path, *n);
    if (s[0] == '-') fail(path, "must be >= 0 (got " + s + ")", *n);
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (errno == ERANGE) fail(path, "out of range for a 64-bit unsigned integer (got " + s + ")", *n);
    out = static_cast<std::uint64_t>(v);
  }

  void field(const char* key, int& out) {
    const Node* n = lookup(key);
    if (!n) return;
    const std::string path = child_path(key);
    const std::string s = integer_text(path, *n);
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (errno == ERANGE || v < INT_MIN || v > INT_MAX) fail(path, "integer out of range (got " + s + ")", *n);
    out = static_cast<int>(v);
  }

  template <std::size_t N>
  void list(const char* key, std::array<double, N>& out, Shape shape) {
    if (const Node* n = lookup(key)) read_list(child_path(key), *n, out, shape);
  }

  /// A list sized by the arm (Shape kJoints, kParams, kJointsOfArm). Absent: the default, which
  /// must have the arm's length or be uniform (then broadcast); a two-link default is refused.
  void list(const char* key, std::vector<double>& out, Shape shape) {
    const std::string path = child_path(key);
    const Node* n = lookup(key);
    const bool linear_only = shape == Shape::kJointsOfArm || shape == Shape::kLinearJoints;
    if (linear_only && arm_.model != ArmModelKind::kLinear) {  // arm.J / arm.damping: unused, kept as written
      if (n && n->is_scalar()) out.assign(out.size(), to_double(path, *n, ""));
      else if (n && n->is_sequence()) out = read_numbers(path, *n);
      else if (n) fail(path, "expected a list of numbers or one number, got " + describe(*n), *n);
      return;
    }
    if (shape == Shape::kJointsOfArm) {  // arm.model linear: its length is n (6.9)
      if (!n) return;
      if (!n->is_sequence() || n->children.empty())
        fail(path, "expected a list of numbers, one per joint (with arm.model linear its length is the joint "
                   "count n), got " + (n->is_sequence() ? std::string("an empty list") : describe(*n)), *n);
      if (n->children.size() > static_cast<std::size_t>(kMaxJoints))
        fail(path, "at most " + std::to_string(kMaxJoints) + " joints, got a list of " +
                       std::to_string(n->children.size()), *n);
      out = read_numbers(path, *n);
      return;
    }
    const bool per_joint = shape != Shape::kParams;
    if (!per_joint && !adapts_arm_params(controller_.type)) {  // unused by wave / tdpa: kept as written
      if (n && n->is_scalar()) out.assign(out.size(), to_double(path, *n, ""));
      else if (n && n->is_sequence()) out = read_numbers(path, *n);
      else if (n) fail(path, "expected a list of numbers or one number, got " + describe(*n), *n);
      return;
    }
    const std::size_t want =
        static_cast<std::size_t>(per_joint ? arm_joint_count(arm_) : arm_param_count(arm_));
    const std::string what = per_joint ? "per joint, n = " + std::to_string(want) + " for this arm"
                                       : "per arm parameter, P = " + std::to_string(want) + " for this arm";
    if (!n) {
      if (out.size() == want) return;
      if (!out.empty() && std::all_of(out.begin(), out.end(), [&](double x) { return x == out[0]; })) {
        out.assign(want, out[0]);  // a uniform default: the same value for every joint (parameter)
        return;
      }
      ctx_.fail(path, "the default " + format_numbers(out) + " is the two-link arm's; set " + std::to_string(want) +
                          " values (or one) for this arm (" + what + ")");
    }
    if (n->is_scalar()) {
      out.assign(want, to_double(path, *n, ""));
      return;
    }
    const std::string expect = "expected a list of " + std::to_string(want) + " numbers (" + what + ") or one number";
    if (!n->is_sequence()) fail(path, expect + ", got " + describe(*n), *n);
    if (n->children.size() != want) fail(path, expect + ", got a list of " + std::to_string(n->children.size()), *n);
    out = read_numbers(path, *n);
  }

  /// A parameter list (length P; kTargetParams: arm_target_param_count) that may be unset: absent
  /// keeps it, null unsets it (empty).
  void optional_list(const char* key, bool& is_set, std::vector<double>& out, Shape shape) {
    const Node* n = lookup(key);
    if (!n) return;
    if (n->is_null()) {  // explicit null: not set
      is_set = false;
      out.clear();
      return;
    }
    const std::string path = child_path(key);
    if (!adapts_arm_params(controller_.type)) {  // unused by wave / tdpa: kept as written
      if (!n->is_sequence()) fail(path, "expected a list of numbers or null, got " + describe(*n), *n);
      out = read_numbers(path, *n);
      is_set = true;
      return;
    }
    const bool standard = shape == Shape::kTargetParams && arm_.model == ArmModelKind::kChain;
    const std::size_t want =
        static_cast<std::size_t>(shape == Shape::kTargetParams ? arm_target_param_count(arm_) : arm_param_count(arm_));
    const std::string what = standard ? "the 10 standard parameters [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, "
                                        "I_yz, I_zz] of each link, 10 n = "
                                      : "per arm parameter, P = ";
    const std::string expect =
        "expected a list of " + std::to_string(want) + " numbers (" + what + std::to_string(want) + " for this arm) or null";
    if (!n->is_sequence()) fail(path, expect + ", got " + describe(*n), *n);
    if (n->children.size() != want) fail(path, expect + ", got a list of " + std::to_string(n->children.size()), *n);
    out = read_numbers(path, *n);
    is_set = true;
  }

  void windows(const char* key, std::vector<OutageWindow>& out) {
    const Node* n = lookup(key);
    if (!n) return;
    const std::string path = child_path(key);
    out.clear();
    if (n->is_null()) return;
    if (!n->is_sequence()) fail(path, "expected a list of [start_s, end_s] pairs, got " + describe(*n), *n);
    for (std::size_t i = 0; i < n->children.size(); ++i) {
      const Node& w = n->children[i];
      const std::string element = "element [" + std::to_string(i) + "]";
      if (!w.is_sequence() || w.children.size() != 2)
        fail(path, element + ": expected a pair [start_s, end_s], got " +
                       (w.is_sequence() ? "a list of " + std::to_string(w.children.size()) : describe(w)), w);
      out.push_back({to_double(path, w.children[0], element + " start_s"),
                     to_double(path, w.children[1], element + " end_s")});
    }
  }

  template <class E, std::size_t N>
  void enumeration(const char* key, E& out, const EnumName<E> (&names)[N]) {
    const Node* n = lookup(key);
    if (!n) return;
    const std::string path = child_path(key);
    if (!n->is_scalar()) fail(path, "expected one of " + enum_choices(names) + ", got " + kind_name(*n), *n);
    std::vector<std::string> choices;
    for (const auto& e : names) {
      if (n->text == e.name) {
        out = e.value;
        return;
      }
      choices.push_back(e.name);
    }
    fail(path, "must be one of " + enum_choices(names) + " (got '" + n->text + "')" + suggestion(n->text, choices),
         *n);
  }

 private:
  using Entry = const Node*;  ///< a map entry: its key, key_line and value
  struct Frame {  // hash lookups, so a section with many keys costs linear time
    std::string path;
    std::vector<Entry> entries;                               ///< in file order
    std::vector<char> asked;                                  ///< per entry: the schema asked for its key
    std::unordered_map<std::string_view, std::size_t> index;  ///< key (the tree's text) -> entries position
    std::vector<const char*> known;  ///< the keys the schema asked for (its literals), in schema order
  };

  std::string child_path(const char* key) const {
    const std::string& p = frames_.back().path;
    return p.empty() ? std::string(key) : p + "." + key;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& detail, const Node& at) const {
    ctx_.fail(path, detail, at.line);
  }

  void push(std::string path, const Node* map) {
    Frame f;
    f.path = std::move(path);
    if (map) {
      f.entries.reserve(map->children.size());
      f.asked.assign(map->children.size(), 0);
      for (const Node& e : map->children) {
        const auto [it, fresh] = f.index.emplace(e.key, f.entries.size());
        if (!fresh)
          ctx_.fail(f.path.empty() ? e.key : f.path + "." + e.key,
                    "duplicate key (first given on line " + std::to_string(f.entries[it->second]->key_line) + ")",
                    e.key_line);
        f.entries.push_back(&e);
      }
    }
    frames_.push_back(std::move(f));
  }

  // Closes the current section: every key in it must have been asked for.
  void pop() {
    const Frame& f = frames_.back();
    for (std::size_t i = 0; i < f.entries.size(); ++i) {
      if (f.asked[i]) continue;
      const Entry e = f.entries[i];
      std::vector<std::string> known;  // each once, in the order first asked
      for (const char* k : f.known)
        if (std::find(known.begin(), known.end(), k) == known.end()) known.emplace_back(k);
      std::string choices;
      for (const auto& k : known) choices += (choices.empty() ? "" : ", ") + k;
      ctx_.fail(f.path.empty() ? e->key : f.path + "." + e->key,
                "unknown key" + suggestion(e->key, known) + "; known keys here: " + choices, e->key_line);
    }
    frames_.pop_back();
  }

  // The node of `key` in the current section (nullptr if absent); marks the key as known.
  const Node* lookup(const char* key) {
    Frame& f = frames_.back();
    f.known.push_back(key);
    const auto it = f.index.find(std::string_view(key));
    if (it == f.index.end()) return nullptr;
    f.asked[it->second] = 1;
    const Node* e = f.entries[it->second];
    if (ctx_.records_lines()) ctx_.record_line(child_path(key), e->is_null() ? e->key_line : e->line);
    if (const Node* t = tagged_node(*e))  // the schema gives every key its type: a tag would be ignored
      fail(child_path(key), "YAML tags are not supported (got " + written_tag(t->tag) +
                                "): write a number or true/false plain, a string plain or in double quotes", *t);
    return e;
  }

  static std::string describe(const Node& n) {
    if (!n.is_scalar()) return kind_name(n);
    return (is_explicit_string(n) ? "the string '" : "'") + n.text + "'";
  }

  double to_double(const std::string& path, const Node& n, const std::string& element) const {
    const std::string where = element.empty() ? "" : element + ": ";
    if (!n.is_scalar()) fail(path, where + "expected a number, got " + kind_name(n), n);
    const std::string& s = n.text;
    if (is_explicit_string(n)) fail(path, where + "expected a number, got the string '" + s + "'", n);
    double v = 0.0;
    switch (parse_decimal(s, v)) {  // the CSV readers' rule too (decimal_number.hpp)
      case NumberText::kNonFinite: fail(path, where + "must be a finite number (got " + s + ")", n);
      case NumberText::kNotANumber: fail(path, where + "expected a number, got '" + s + "'", n);
      case NumberText::kHexadecimal:
        fail(path, where + "expected a decimal number, got the hexadecimal '" + s + "' (write it in decimal)", n);
      case NumberText::kOk: break;
    }
    return v;
  }

  std::string integer_text(const std::string& path, const Node& n) const {
    if (!n.is_scalar() || is_explicit_string(n)) fail(path, "expected an integer, got " + describe(n), n);
    const std::string& s = n.text;
    std::size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
    if (i == s.size()) fail(path, "expected an integer, got '" + s + "'", n);
    for (; i < s.size(); ++i)
      if (s[i] < '0' || s[i] > '9') fail(path, "expected an integer, got '" + s + "'", n);
    return s[0] == '+' ? s.substr(1) : s;
  }

  std::vector<double> read_numbers(const std::string& path, const Node& n) const {
    std::vector<double> v(n.children.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = to_double(path, n.children[i], "element [" + std::to_string(i) + "]");
    return v;
  }

  template <std::size_t N>
  void read_list(const std::string& path, const Node& n, std::array<double, N>& out, Shape) const {
    const std::string want = "a list of " + std::to_string(N) + " numbers";
    if (!n.is_sequence()) fail(path, "expected " + want + ", got " + describe(n), n);
    if (n.children.size() != N)
      fail(path, "expected " + want + ", got a list of " + std::to_string(n.children.size()), n);
    std::array<double, N> v{};
    for (std::size_t i = 0; i < N; ++i)
      v[i] = to_double(path, n.children[i], "element [" + std::to_string(i) + "]");
    out = v;
  }

  ParseContext& ctx_;
  const ArmConfig& arm_;
  const ControllerConfig& controller_;
  ArmConfig& arm_mut_;  // the same arm: its urdf_path is resolved when the section ends
  std::vector<Frame> frames_;
};

}  // namespace

void read_experiment(const ConfigNode& root, ParseContext& ctx, ExperimentConfig& cfg) {
  // A `pairs` list is the launchers' (launch_scripts/lib/pairs.py): they write one config per pair.
  if (const ConfigNode* pairs = root.is_map() ? root.find("pairs") : nullptr)
    ctx.fail("pairs", "the launcher (launch_scripts/run.sh, run_hosts.sh) expands a pairs list into one config per "
                      "pair: give a program one pair's config (OUT/pairs/<name>/config.yaml)", pairs->line);
  YamlReader reader(ctx, root, cfg);
  visit_experiment(reader, cfg);
  reader.finish();
}

}  // namespace teleop::config_detail
