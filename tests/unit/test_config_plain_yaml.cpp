// The loader's YAML subset parser (common/src/config/config_plain_yaml.hpp) against YAML::Load:
// every document it accepts gives YAML::Load's tree (types, tags, styles, scalars, key order,
// duplicates), and documents outside the subset give nullopt (the loader then uses YAML::Load).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../../common/src/config/config_plain_yaml.hpp"

namespace {

using teleop::config_detail::parse_plain_yaml;
using teleop::config_detail::parse_plain_yaml_value;

std::string tree(const YAML::Node& n) {  // every property the reader can see, but marks
  std::string s = std::to_string(static_cast<int>(n.Type())) + "<" + n.Tag() + ">";
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return s + "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      s += "[" + std::to_string(static_cast<int>(n.Style()));
      for (const auto& e : n) s += " " + tree(e);
      return s + "]";
    case YAML::NodeType::Map:
      s += "{" + std::to_string(static_cast<int>(n.Style()));
      for (const auto& kv : n) s += " " + tree(kv.first) + ": " + tree(kv.second);
      return s + "}";
    default: return s;
  }
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(PlainYaml, ShippedConfigsGiveYamlLoadsTree) {
  int parsed = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(TELEOP_SOURCE_DIR) + "/config")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string text = read(e.path());
    const auto plain = parse_plain_yaml(text);
    if (!plain) continue;  // outside the subset (a block list, ...)
    ++parsed;
    EXPECT_EQ(tree(*plain), tree(YAML::Load(text))) << e.path();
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
    EXPECT_EQ(tree(*plain), tree(YAML::Load(text))) << text;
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
    EXPECT_EQ(tree(*plain), tree(YAML::Load(v))) << v;
  }
  for (const char* v : {"", "{a:1}", "'s'", "a b", "a: 1", "1\n2"}) EXPECT_FALSE(parse_plain_yaml_value(v)) << v;
}

}  // namespace
