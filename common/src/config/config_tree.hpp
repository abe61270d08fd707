#pragma once
// Private: a parsed config document as the reader sees it (kinds, scalars and whether they were
// quoted, keys in file order with duplicates, line numbers), built by the subset parser
// (config_plain_yaml.cpp) or converted from YAML::Load's tree (from_yaml), so the reader and the
// overrides walk small plain nodes instead of yaml-cpp's reference-counted ones.
#include <cstddef>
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
  std::string tag;      ///< an explicit YAML tag (!!int, !custom; not the "!" of a quoted scalar), else empty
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

/// Thrown by from_yaml when the tree has more than its node cap: anchors and aliases repeat a node at
/// every use, so a few hundred bytes can stand for billions of nodes (YAML::Load shares them, the
/// ConfigNode tree would copy each).
struct TooManyYamlNodes {
  std::size_t cap;
  int line;  ///< 1-based line of the node that went past the cap, 0 if none
};

/// The node cap of a text of `text_bytes` bytes: a document without aliases has at most about one
/// node per byte (a key and its empty value in "{a,b}" take two bytes), so twice that, plus a few, is
/// never reached by one.
inline std::size_t yaml_node_cap(std::size_t text_bytes) { return 2 * text_bytes + 16; }

/// What TooManyYamlNodes means, for the ConfigError.
inline std::string too_many_nodes_message(std::size_t cap, std::size_t text_bytes) {
  return "expands to more than " + std::to_string(cap) + " YAML nodes from " + std::to_string(text_bytes) +
         " bytes of text (at most 2 per byte + 16): anchors and aliases (&name, *name) repeat a node at every "
         "use; write the values out";
}

/// YAML::Load's tree as ConfigNodes (lines from the marks; tag "!" or !!str: quoted; another explicit
/// tag is kept in `tag` for the reader to refuse). Throws TooManyYamlNodes past max_nodes nodes
/// (aliases counted at every use).
ConfigNode from_yaml(const YAML::Node& node, std::size_t max_nodes);

}  // namespace teleop::config_detail
