#pragma once
// Private: a parsed config document as the reader sees it (kinds, scalars and whether they were
// quoted, keys in file order with duplicates, line numbers), built by the subset parser
// (config_plain_yaml.cpp) or converted from YAML::Load's tree (from_yaml), so the reader and the
// overrides walk small plain nodes instead of yaml-cpp's reference-counted ones.
#include <string>
#include <utility>
#include <vector>

namespace YAML {
class Node;
}

namespace teleop::config_detail {

struct ConfigNode {
  enum class Kind : unsigned char { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  bool quoted = false;  ///< a scalar in quotes (or tagged !!str): a string even if it reads as a number
  int line = 0;         ///< 1-based line of the value, 0 if it has none (an override's value)
  int key_line = 0;     ///< map entries: 1-based line of the key, 0 if none
  std::string key;      ///< map entries: the key ("<non-scalar key>" for a key that is no scalar)
  std::string text;     ///< scalars: the text
  std::vector<ConfigNode> children;  ///< sequence elements or map entries, in document order

  bool is_null() const { return kind == Kind::kNull; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  bool is_sequence() const { return kind == Kind::kSequence; }
  bool is_map() const { return kind == Kind::kMap; }
  /// A map's first entry called `k`, nullptr if none.
  const ConfigNode* find(const std::string& k) const {
    for (const ConfigNode& c : children)
      if (c.key == k) return &c;
    return nullptr;
  }
  ConfigNode* find(const std::string& k) { return const_cast<ConfigNode*>(std::as_const(*this).find(k)); }
};

/// YAML::Load's tree as ConfigNodes (lines from the marks; tag "!" or !!str: quoted).
ConfigNode from_yaml(const YAML::Node& node);

}  // namespace teleop::config_detail
