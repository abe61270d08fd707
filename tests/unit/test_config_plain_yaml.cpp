// The loader's YAML subset parser (common/src/config/config_plain_yaml.hpp) against YAML::Load:
// every document it accepts gives from_yaml(YAML::Load)'s tree (kinds, quoted or not, scalars, key
// order, duplicates, lines), and documents outside the subset give nullopt (the loader then uses YAML::Load).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <random>
#include <fstream>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "../../common/src/config/config_plain_yaml.hpp"
#include "unit_shared.hpp"

namespace {

using teleop::config_detail::parse_plain_yaml;
using teleop::config_detail::parse_plain_yaml_value;

using teleop::config_detail::ConfigNode;
using teleop::config_detail::from_yaml;

// Every property the reader can see: kind, quoted, text, keys in order with duplicates, and the
// lines of keys and values (a null's line is left out: yaml-cpp marks an empty value at the next token).
std::string tree(const ConfigNode& n) {
  std::string s = std::to_string(static_cast<int>(n.kind));
  if (!n.key.empty() || n.key_line) s = n.key + "@" + std::to_string(n.key_line) + ": " + s;
  if (!n.is_null()) s += "@" + std::to_string(n.line);
  switch (n.kind) {
    case ConfigNode::Kind::kScalar: return s + (n.quoted ? "\"" : "'") + n.text + "'";
    case ConfigNode::Kind::kSequence:
    case ConfigNode::Kind::kMap:
      s += n.is_map() ? "{" : "[";
      for (const auto& e : n.children) s += " " + tree(e);
      return s + (n.is_map() ? "}" : "]");
    default: return s;
  }
}

void strip_lines(ConfigNode& n) {
  n.line = n.key_line = 0;
  for (auto& c : n.children) strip_lines(c);
}

std::string yaml_tree(const std::string& text) { return tree(from_yaml(YAML::Load(text), teleop::config_detail::yaml_node_cap(text.size()))); }

using teleop::test::read_file;

TEST(PlainYaml, ShippedConfigsGiveYamlLoadsTree) {
  int parsed = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(TELEOP_SOURCE_DIR) + "/config")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string text = read_file(e.path());
    const auto plain = parse_plain_yaml(text);
    if (!plain) continue;  // outside the subset (a block list, ...)
    ++parsed;
    EXPECT_EQ(tree(*plain), yaml_tree(text)) << e.path();
  }
  EXPECT_GE(parsed, 6);  // case1, case2, panda, ... are inside it
}

TEST(PlainYaml, SubsetDocumentsGiveYamlLoadsTree) {
  for (const char* text : {
           "a: 1\n",
           "a:\n  b: x   # comment\n  c:\n    d: [1, -2.5e-3, [3, 4], []]\n  e: \"q # not a comment\"\n",
           "# only\n\nroot:\n\n  k: ~\n  n: null\n  m:\n  z: [~, NULL, a/b.c]\nnext: \"\"\n",
           "x: 1\nx: 2\n",  // duplicates are kept, in order, as YAML::Load keeps them
           "a:\n    deep: 1\n    deeper:\n          x: y\nb: -\n",
           "  indented: 1\n  same: 2\n",
           "last:",
           "ge: {p: 0.0, q: [1, {r: ~}], s: {}}  # flow maps\nt: {}\n",
       }) {
    const auto plain = parse_plain_yaml(text);
    if (std::string(text).find("b: -") != std::string::npos) {
      EXPECT_FALSE(plain) << text;  // "-" alone: a block list entry
      continue;
    }
    ASSERT_TRUE(plain) << text;
    EXPECT_EQ(tree(*plain), yaml_tree(text)) << text;
  }
}

TEST(PlainYaml, OutsideTheSubsetIsLeftToYamlLoad) {
  for (const char* text : {
           "", "# nothing\n", "{}\n", "a: {b:1}\n", "a: {b: 1, }\n", "a: 'single'\n", "a: \"esc\\n\"\n", "a:\n- 1\n- 2\n",
           "a: [1,\n  2]\n", "a: x y\n", "a:b\n", "a: &anchor 1\n", "a: !tag 1\n", "\"q\": 1\n", "a:\tb\n",
           "a: 1\r\n", "a: caf\xc3\xa9\n", "---\na: 1\n", "a: 1\n  b: 2\n", "a:\n    b: 1\n  c: 2\n",
           "null: 1\n", "a: [1, 2,]\n", "a: [1 2]\n", "a: |\n  text\n", "a: 1 # c\nb: http://x\n",
       })
    EXPECT_FALSE(parse_plain_yaml(text)) << text;
}

TEST(PlainYaml, OverrideValues) {
  for (const char* v : {"60", "[1, 2]", "\"s\"", "~", "two_link", "-1e-3", "[[0, 1], [2, 3]]", "[]", "x # c", "{a: 1}"}) {
    const auto plain = parse_plain_yaml_value(v);
    ASSERT_TRUE(plain) << v;
    ConfigNode loaded = from_yaml(YAML::Load(v), teleop::config_detail::yaml_node_cap(std::string(v).size()));
    strip_lines(loaded);  // an override's value has no lines (YAML::Load marks line 1 of its text)
    EXPECT_EQ(tree(*plain), tree(loaded)) << v;
  }
  for (const char* v : {"", "{a:1}", "'s'", "a b", "a: 1", "1\n2"}) EXPECT_FALSE(parse_plain_yaml_value(v)) << v;
}

}  // namespace

// Differential property: on random documents near the subset (block maps at random indents, plain
// and quoted scalars with characters inside and outside the subset, nested flow collections,
// comments, blank lines, stray YAML syntax), whenever the subset parser answers, YAML::Load parses
// the same text to the same tree; where YAML::Load refuses a text, the subset parser must not answer.
namespace {

struct DocGen {
  std::mt19937 rng;
  bool noisy = true;  // false: only what the shipped configs use (keys, plain and quoted scalars, flow lists)
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }
  std::string one_of(std::initializer_list<const char*> xs) { return *(xs.begin() + pick(static_cast<int>(xs.size()))); }

  std::string scalar() {
    switch (noisy ? pick(6) : pick(5) % 3 == 2 ? 4 : pick(2) == 0 ? 0 : pick(2) ? 1 : 2) {
      case 0: return one_of({"1", "-2.5e-3", "0x1F", "1_000", ".5", "+3", "true", "no", "~", "null", "NULL", "Null"});
      case 1: return one_of({"two_link", "a/b.c", "case1", "x-y", "e", "-", "--", "1e", "A9"});
      case 2:
        if (!noisy) return "\"" + one_of({"", "q", "a # b", "c: d", "q'", "x/y"}) + "\"";
        return "\"" + one_of({"", "q", "a # b", "c: d", "esc\\n", "tab\\t", "u\\u00e9", "sl\\\\", "q'"}) + "\"";
      case 3: return one_of({"'s'", "x y", "a:b", "a: b", "&an 1", "*al", "!t 1", "|", ">", "%x", "@x", "`x", "a,b"});
      case 4: return flow(2);
      default: {
        std::string s;
        const int n = 1 + pick(6);
        for (int i = 0; i < n; ++i) s += "ab9_.+-/~:#'\", []{}\t&*!?"[pick(26)];
        return s;
      }
    }
  }
  std::string flow(int depth) {
    const bool map = pick(3) == 0;
    std::string s = map ? "{" : "[";
    const int n = pick(4);
    for (int i = 0; i < n; ++i) {
      if (i) s += noisy ? one_of({", ", ",", " , ", ",  "}) : ", ";
      if (map) s += one_of({"k", "p", "q", "k2"}) + std::string(noisy ? one_of({": ", ":", ":  "}) : ": ");
      s += depth > 0 && pick(4) == 0 ? flow(depth - 1) : scalar_flat();
    }
    if (noisy && pick(10) == 0) s += ",";
    return s + (map ? "}" : "]");
  }
  std::string scalar_flat() {
    if (!noisy) return one_of({"1", "-2", "x", "~", "\"s\"", "a/b", "3.5e2", "[]", "{}", "null", "true"});
    return one_of({"1", "-2", "x", "~", "\"s\"", "a/b", "3.5e2", "[]", "{}", "'q'", "a b"});
  }

  std::string document() {
    std::string text;
    const int lines = 1 + pick(10);
    int indent = 0, last_indent = 0;
    bool open_key = false;  // the previous key had no value: a nested block may follow
    for (int i = 0; i < lines; ++i) {
      switch (pick(12)) {
        case 0: text += "\n"; continue;
        case 1: text += std::string(pick(4), ' ') + "# c " + scalar_flat() + "\n"; continue;
        case 2:
          if (!noisy) break;
          text += one_of({"---\n", "- 1\n", "  - x\n", "...\n", "? k\n", "\t\n", "a: 1\r\n"}); continue;
        default: break;
      }
      const int change = pick(5);
      if (change == 0 && (noisy || open_key)) indent += 2;
      else if (change == 1 && indent >= 2) indent -= 2;
      else if (change == 2 && noisy) indent = pick(3) * 2 + pick(2);  // sometimes an odd indent
      if (!noisy && !open_key && indent > last_indent) indent = last_indent;
      text += std::string(indent, ' ');
      text += noisy ? one_of({"a", "b", "run", "key_1", "x9", "K", "\"q\"", "a b", "null"})
                    : one_of({"a", "b", "run", "key_1", "x9", "K", "rate_hz", "q0"});
      text += noisy ? one_of({":", ": ", ":  ", ":\t"}) : ":";
      open_key = pick(3) == 0;
      if (!open_key) text += (noisy ? "" : " ") + scalar();
      last_indent = indent;
      if (pick(5) == 0) text += noisy ? one_of({" # tail", "  #x", "#x"}) : "  # tail";
      text += "\n";
    }
    if (pick(8) == 0 && !text.empty()) text.pop_back();  // no final newline
    return text;
  }
};

}  // namespace

TEST(PlainYaml, RandomDocumentsNearTheSubsetGiveYamlLoadsTreeOrAreLeftToIt) {
  DocGen gen{std::mt19937(20261215)};
  int answered = 0, refused_by_yaml = 0;
  for (int i = 0; i < 20000; ++i) {
    gen.noisy = i % 2 == 1;
    const std::string text = gen.document();
    const auto plain = parse_plain_yaml(text);
    std::optional<ConfigNode> loaded;
    try {
      loaded = from_yaml(YAML::Load(text), teleop::config_detail::yaml_node_cap(text.size()));
    } catch (const YAML::Exception&) {
      ++refused_by_yaml;
    }
    if (!plain) continue;
    ++answered;
    ASSERT_TRUE(loaded) << "the subset parser answered a text YAML::Load refuses:\n" << text;
    ASSERT_EQ(tree(*plain), tree(*loaded)) << text;
  }
  // The generator reaches both sides: many texts inside the subset, many YAML::Load refuses.
  EXPECT_GT(answered, 4000);
  EXPECT_GT(refused_by_yaml, 1000);
  std::printf("subset parser answered %d of 20000 random documents (all equal to YAML::Load's tree); YAML::Load "
              "refused %d\n", answered, refused_by_yaml);
}
